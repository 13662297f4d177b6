#pragma once
// Counter-based random numbers: a value depends only on (seed, stream, index), so results are
// identical whatever the thread partition.
#include <cmath>
#include <cstdint>
#include <random>

namespace unilips::sim {

inline uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

struct CounterRng {
  uint64_t state;
  CounterRng(uint64_t seed, uint64_t stream, uint64_t index)
      : state(mix64(seed ^ mix64(stream ^ mix64(index)))) {}
  uint64_t next() { return state = mix64(state); }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {                                                           // Box-Muller
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
};

// Uniform sample in [a, b) from a sequential generator (world building).
inline float uniformIn(std::mt19937_64& rng, float a, float b) {
  return std::uniform_real_distribution<float>(a, b)(rng);
}

}  // namespace unilips::sim
