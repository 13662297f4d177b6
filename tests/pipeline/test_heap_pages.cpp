// The GLIBC_TUNABLES value for huge heap pages: added to what is set, never twice, and the
// user's own hugetlb setting kept.
#include <gtest/gtest.h>

#include "unilips/pipeline/heap_pages.hpp"

namespace {

using unilips::pipeline::tunablesWithHeapHugePages;

TEST(HeapPages, TunableAddedToWhatIsSet) {
  EXPECT_EQ(tunablesWithHeapHugePages(nullptr), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunablesWithHeapHugePages(""), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunablesWithHeapHugePages("glibc.malloc.trim_threshold=1048576"),
            "glibc.malloc.trim_threshold=1048576:glibc.malloc.hugetlb=1");
}

TEST(HeapPages, NoRestartWhenHugetlbIsSetAlready) {
  EXPECT_FALSE(tunablesWithHeapHugePages("glibc.malloc.hugetlb=1").has_value());
  EXPECT_FALSE(tunablesWithHeapHugePages("glibc.malloc.hugetlb=0").has_value());  // the user's
  EXPECT_FALSE(
      tunablesWithHeapHugePages("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1").has_value());
}

}  // namespace
