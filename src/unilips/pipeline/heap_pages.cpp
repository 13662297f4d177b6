#include "unilips/pipeline/heap_pages.hpp"

#include <cstdlib>
#include <cstring>

#if defined(__linux__) && defined(__GLIBC__)
#include <unistd.h>
#endif

namespace unilips::pipeline {

std::optional<std::string> tunablesWithHeapHugePages(const char* current) {
  const std::string now = current ? current : "";
  if (now.find("glibc.malloc.hugetlb") != std::string::npos) return std::nullopt;
  return now.empty() ? std::string("glibc.malloc.hugetlb=1") : now + ":glibc.malloc.hugetlb=1";
}

void restartWithHeapHugePages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__)
  const char* opt_out = std::getenv("UNILIPS_HEAP_HUGE_PAGES");
  if (opt_out && std::strcmp(opt_out, "0") == 0) return;
  const std::optional<std::string> tunables =
      tunablesWithHeapHugePages(std::getenv("GLIBC_TUNABLES"));
  if (!tunables) return;  // set already: by the user, or by this restart
  if (::setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  ::unsetenv("GLIBC_TUNABLES");  // exec failed (no /proc?): go on without
#else
  (void)argv;
#endif
}

}  // namespace unilips::pipeline
