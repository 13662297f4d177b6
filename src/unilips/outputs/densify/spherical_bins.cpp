// BinGrid::binsOf: BinGrid::binOf over arrays. This file is compiled with -fno-math-errno and
// -fno-trapping-math (CMakeLists.txt), which change no result but let the compiler turn the
// loop below into SIMD code: the square roots need not set errno, and the division of the
// angle folding may run for lanes whose result is then discarded. The expressions are those of
// binOf, in the same order, so the bins are the same (tests: SphericalBins.*).
#include "unilips/outputs/densify/spherical_bins.hpp"

#include <algorithm>
#include <cmath>

#include "unilips/core/axis_chunks.hpp"
#include "unilips/core/simd_clones.hpp"

namespace unilips::densify::detail {
namespace {

// approxAtan2 without branches: the same operations, selected instead of jumped over.
inline float atan2Lanes(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float big = std::max(ax, ay);
  const float t = std::min(ax, ay) / big, s = t * t;
  float a =
      t * (0.9998660f + s * (-0.3302995f + s * (0.1801410f + s * (-0.0851330f + s * 0.0208351f))));
  a = ay > ax ? 0.5f * kPi - a : a;
  a = x < 0.f ? kPi - a : a;
  a = y < 0.f ? -a : a;
  return big == 0.f ? 0.f : a;
}

// A finite value as it is; NaN or a huge value (a point that is not finite) becomes 0 before
// the conversion to int, which is undefined for them.
inline float tame(float v) {
  return v >= -1e6f && v <= 1e6f ? v : 0.f;
}

// AVX2 and AVX-512 copies (8 and 16 lanes) are picked at load time where the CPU has them: the
// same operations on wider registers, so the same bins (no fused multiply-add, which would
// round differently: core/simd_clones.hpp).
UNILIPS_SIMD_CLONES void binLanes(const BinGrid& g, const float* x, const float* y, const float* z,
                                  std::size_t n, uint32_t* out) {
  const int cols = g.cols, rows = g.rows;
  const float cols_per_rad = g.cols_per_rad, rows_per_rad = g.rows_per_rad;
  for (std::size_t i = 0; i < n; ++i) {
    const float horizontal = std::sqrt(x[i] * x[i] + y[i] * y[i]);
    int col = static_cast<int>(tame((atan2Lanes(y[i], x[i]) + kPi) * cols_per_rad));
    int row = static_cast<int>(tame((atan2Lanes(z[i], horizontal) + 0.5f * kPi) * rows_per_rad));
    col = col >= cols ? col - cols : col;
    col = std::min(std::max(col, 0), cols - 1);
    row = std::min(std::max(row, 0), rows - 1);
    out[i] = static_cast<uint32_t>(row) * static_cast<uint32_t>(cols) + static_cast<uint32_t>(col);
  }
}

}  // namespace

void BinGrid::binsOf(const Eigen::Vector3f* points, std::size_t n, uint32_t* bins) const {
  core::forAxisChunks(points, n,
                      [&](std::size_t begin, std::size_t m, const float* x, const float* y,
                          const float* z) { binLanes(*this, x, y, z, m, bins + begin); });
}

void BinGrid::binsOf(const float* x, const float* y, const float* z, std::size_t n,
                     uint32_t* bins) const {
  binLanes(*this, x, y, z, n, bins);
}

}  // namespace unilips::densify::detail
