#pragma once
// UNILIPS_AVX2_CLONES before a function with a loop that vectorises: on x86-64 ELF builds with
// GCC or Clang the compiler also emits an AVX2 copy of it, and the dynamic loader picks that
// copy on CPUs that have AVX2 (target_clones, an ifunc). AVX2 brings no fused multiply-add, so
// both copies round alike and give the same results. Elsewhere (other CPUs, macOS, musl) the
// macro is empty and the one portable copy is built.
#include <cstddef>  // the C library's own macros (__GLIBC__)

#if defined(__x86_64__) && defined(__ELF__) && defined(__GLIBC__) && \
    (defined(__GNUC__) || defined(__clang__))
#define UNILIPS_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define UNILIPS_AVX2_CLONES
#endif
