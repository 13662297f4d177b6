#pragma once
// Points given as Eigen vectors, handed to a loop over axis arrays a chunk at a time: the
// vectorised per-point loops (bins, range-image angles, sensor-frame points) read x, y and z
// from arrays of their own.
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>

namespace unilips::core {

// Calls f(begin, m, x, y, z) for p[begin, begin + m), m <= kChunk, in order, with their
// coordinates copied into the axis arrays x, y, z (on the stack).
template <std::size_t kChunk = 256, typename F>
void forAxisChunks(const Eigen::Vector3f* p, std::size_t n, F&& f) {
  alignas(32) float x[kChunk], y[kChunk], z[kChunk];
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t m = std::min(kChunk, n - begin);
    for (std::size_t k = 0; k < m; ++k) {
      x[k] = p[begin + k].x();
      y[k] = p[begin + k].y();
      z[k] = p[begin + k].z();
    }
    f(begin, m, static_cast<const float*>(x), static_cast<const float*>(y),
      static_cast<const float*>(z));
  }
}

}  // namespace unilips::core
