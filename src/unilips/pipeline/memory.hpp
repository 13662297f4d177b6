#pragma once
// Freed heap memory back to the system (glibc's malloc_trim) between stages and between the
// big steps of one, once glibc holds more than kKeepFreedBytes of it: on a long log a step
// leaves hundreds of MB in its arenas (about 300 MB after the static map of a 1000-frame drive,
// its tile tables freed piece by piece), and the next step's peak would stack on that garbage.
// Less is kept for reuse: every page handed back costs a page fault when it is used again
// (about 15 us each on a virtual machine; trimming 29-121 MB at each of the 13 calls of a
// 100-frame run cost 45 k faults, a tenth of its wall time, and lowered no peak).
#include <malloc.h>

#include <cstddef>

namespace unilips::pipeline {

inline constexpr std::size_t kKeepFreedBytes = std::size_t{128} << 20;

inline void releaseFreedMemory() {
  if (::mallinfo2().fordblks > kKeepFreedBytes) ::malloc_trim(0);
}

}  // namespace unilips::pipeline
