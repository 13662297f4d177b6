// core::ScanFlags: packed per-point flags read back as the bytes they were set from (0 / 1).
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "unilips/core/scan_flags.hpp"

using unilips::core::ScanFlags;

TEST(ScanFlags, RoundTripAcrossWordBoundariesAndNonZeroValues) {
  std::mt19937 rng(5);
  std::vector<std::vector<uint8_t>> in;
  for (const std::size_t n : {0, 1, 63, 64, 65, 130, 1000}) {
    std::vector<uint8_t> f(n);
    for (auto& v : f)
      v = rng() % 3 == 0 ? static_cast<uint8_t>(1 + rng() % 255) : 0;  // any non-zero
    in.push_back(f);
  }
  const ScanFlags flags(in);
  ASSERT_EQ(flags.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_EQ(flags.count(i), in[i].size());
    const std::vector<uint8_t> out = flags[i];
    ASSERT_EQ(out.size(), in[i].size());
    for (std::size_t k = 0; k < out.size(); ++k)
      EXPECT_EQ(out[k], in[i][k] != 0 ? 1 : 0) << i << " " << k;
  }
  ScanFlags copy = flags;
  EXPECT_EQ(copy, flags);
  copy.set(3, {1, 0, 1});  // replaces, shorter
  EXPECT_EQ(copy.count(3), 3u);
  EXPECT_EQ(copy[3], (std::vector<uint8_t>{1, 0, 1}));
  EXPECT_FALSE(copy == flags);
  EXPECT_THROW(copy.set(in.size(), {1}), std::out_of_range);
  EXPECT_THROW(copy.count(in.size()), std::out_of_range);
  EXPECT_TRUE(ScanFlags().empty());
  EXPECT_EQ(ScanFlags(4).count(2), 0u);
}
