#pragma once
// Hashes for the open-addressing tables of packed grid keys.
#include <cstdint>

namespace unilips::core {

// splitmix64 finaliser: packed keys of neighbouring cells differ in few bits, and this spreads
// them over the whole word.
inline uint64_t mixBits(uint64_t k) {
  k ^= k >> 31;
  k *= 0x7fb5d329728ea185ULL;
  k ^= k >> 27;
  k *= 0x81dadef4bc2dd44dULL;
  return k ^ (k >> 33);
}

}  // namespace unilips::core
