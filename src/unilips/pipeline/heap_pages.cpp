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
  const char* before = std::getenv("GLIBC_TUNABLES");
  const std::optional<std::string> tunables = tunablesWithHeapHugePages(before);
  if (!tunables) return;  // set already: by the user, or by this restart
  const std::optional<std::string> kept =
      before ? std::optional<std::string>(before) : std::nullopt;
  if (::setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // The exec failed (no /proc?): go on as started, the user's own tunables as they were.
  if (kept)
    ::setenv("GLIBC_TUNABLES", kept->c_str(), 1);
  else
    ::unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

}  // namespace unilips::pipeline
