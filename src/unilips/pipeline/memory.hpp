#pragma once
// Freed heap memory back to the system (glibc's malloc_trim) between stages and between the
// big steps of one: glibc keeps what a step freed in its arenas (about 300 MB after the static
// map of a 1000-frame drive, its tile tables freed piece by piece), so the next step's peak
// would stack on the last one's garbage, and the resident size would not say what is held.
#include <malloc.h>

namespace unilips::pipeline {

inline void releaseFreedMemory() {
  ::malloc_trim(0);
}

}  // namespace unilips::pipeline
