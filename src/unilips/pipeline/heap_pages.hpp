#pragma once
// Transparent huge pages for the heap (glibc 2.35+, tunable glibc.malloc.hugetlb=1). On the
// virtual machines this runs on a first touch of a 4 KB page costs about 15 us, and a run
// touches fresh pages all the time (per-frame buffers of several MB, freed and allocated again):
// about 135 k faults, 2 s of CPU, per 100 frames. With huge pages for the heap it is half as
// many and the run is 5-10 % faster, at the same peak memory (BENCHMARK.md, "End to end").
// glibc reads its tunables only when a program starts, so the long commands start once more
// with the tunable set.
#include <optional>
#include <string>

namespace unilips::pipeline {

// The GLIBC_TUNABLES value with glibc.malloc.hugetlb=1 added to `current` (null or empty: none
// set); nullopt when `current` already sets glibc.malloc.hugetlb (that choice stands).
std::optional<std::string> tunablesWithHeapHugePages(const char* current);

// Runs this program again (execv of /proc/self/exe, the same arguments and environment) with
// GLIBC_TUNABLES from tunablesWithHeapHugePages, once: not when the tunable is already set, nor
// when UNILIPS_HEAP_HUGE_PAGES=0. Returns when it does not restart (then, or when the exec
// fails, the program goes on as it is). Linux with glibc only; elsewhere it returns at once.
void restartWithHeapHugePages(char** argv);

}  // namespace unilips::pipeline
