#pragma once
// UNILIPS_SIMD_CLONES before a function with a loop that vectorises: on x86-64 ELF builds with
// GCC or Clang the compiler also emits an AVX2 copy and an AVX-512 copy (x86-64-v4) of it, and
// the dynamic loader picks the widest one the CPU has (target_clones, an ifunc). Every library
// is compiled with -ffp-contract=off (cmake/UnilipsModule.cmake): the AVX-512 copy could
// otherwise fuse a multiply and an add (one rounding instead of two), so every copy rounds as the
// portable one does and gives the same results. Elsewhere (other CPUs, macOS, musl) the macro is
// empty and the one portable copy is built.
#include <cstddef>  // the C library's own macros (__GLIBC__)

#if defined(__x86_64__) && defined(__ELF__) && defined(__GLIBC__) && \
    (defined(__GNUC__) || defined(__clang__))
#define UNILIPS_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define UNILIPS_SIMD_CLONES
#endif
