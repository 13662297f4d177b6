// RangeImage::atMany: RangeImage::at over arrays, and buildRangeImage's per-point arithmetic
// (range_image_lanes.hpp). This file is compiled with -fno-math-errno and
// -fno-trapping-math (CMakeLists.txt), which change no result but let the compiler turn the
// pixel loop below into SIMD code (square roots need not set errno; the division of the angle
// folding may run for lanes whose result is then discarded). The expressions are those of
// at(), with fastAtan2's own arithmetic (core/atan_lanes.hpp), so the values are the same (test:
// RangeImage.*).
#include "unilips/dynamics/range_image_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "unilips/core/atan_lanes.hpp"
#include "unilips/core/axis_chunks.hpp"
#include "unilips/core/simd_clones.hpp"
#include "unilips/dynamics/range_image.hpp"

namespace unilips::dynamics {
namespace {

using core::detail::atan2Lanes;
using core::detail::kPi;

// The pixel of each point, -1 outside the image. AVX2 and AVX-512 copies (8 and 16 lanes) are
// picked at load time where the CPU has them: the same operations on wider registers (no fused
// multiply-add: core/simd_clones.hpp).
UNILIPS_SIMD_CLONES void pixelLanes(const RangeImage& img, const float* px, const float* py,
                                    const float* pz, std::size_t m, int32_t* pixel) {
  const float rows_f = static_cast<float>(img.rows), el_min = img.el_min_rad, res = img.res_rad;
  const int cols = img.cols;
  for (std::size_t i = 0; i < m; ++i) {
    // at(): row = floor(t) inside [0, rows) <=> 0 <= t < rows, where floor(t) = int(t).
    const float t = (atan2Lanes(pz[i], std::sqrt(px[i] * px[i] + py[i] * py[i])) - el_min) / res;
    const bool inside = t >= 0.f && t < rows_f;
    const int row = static_cast<int>(inside ? t : 0.f);
    int col = static_cast<int>((atan2Lanes(py[i], px[i]) + kPi) / res);
    col = col >= cols ? col - cols : (col < 0 ? col + cols : col);
    pixel[i] = inside ? row * cols + col : -1;
  }
}

// buildRangeImage's angles: the squared range as Eigen's squaredNorm() sums it for a 3-vector,
// x^2 + (y^2 + z^2), and the elevation and column as at() computes them.
UNILIPS_SIMD_CLONES void angleLanes(const float* px, const float* py, const float* pz,
                                    std::size_t m, float res, int cols, float* r_sq, float* el,
                                    int32_t* col) {
  for (std::size_t i = 0; i < m; ++i) {
    r_sq[i] = px[i] * px[i] + (py[i] * py[i] + pz[i] * pz[i]);
    el[i] = atan2Lanes(pz[i], std::sqrt(px[i] * px[i] + py[i] * py[i]));
    int c = static_cast<int>((atan2Lanes(py[i], px[i]) + kPi) / res);
    col[i] = c >= cols ? c - cols : (c < 0 ? c + cols : c);
  }
}

UNILIPS_SIMD_CLONES void rowLanes(const float* el, std::size_t n, float el_min, float res, int rows,
                                  int32_t* row) {
  for (std::size_t i = 0; i < n; ++i) {
    // Below el_min (or NaN) t is not >= 0; int() of it would be undefined.
    const float t = (el[i] - el_min) / res;
    const int r = static_cast<int>(t >= 0.f && t < 1e9f ? t : 0.f);
    row[i] = std::min(rows - 1, r);
  }
}

}  // namespace

namespace detail {

void scanAngles(const Eigen::Vector3f* p, std::size_t n, float res_rad, int cols, float* r_sq,
                float* el, int32_t* col) {
  core::forAxisChunks(
      p, n, [&](std::size_t begin, std::size_t m, const float* x, const float* y, const float* z) {
        angleLanes(x, y, z, m, res_rad, cols, r_sq + begin, el + begin, col + begin);
      });
}

void rowsOf(const float* el, std::size_t n, float el_min_rad, float res_rad, int rows,
            int32_t* row) {
  rowLanes(el, n, el_min_rad, res_rad, rows, row);
}

}  // namespace detail

void RangeImage::atMany(const float* x, const float* y, const float* z, std::size_t n,
                        float* out) const {
  if (min_range.empty()) {
    std::fill(out, out + n, 0.f);
    return;
  }
  constexpr std::size_t kChunk = 256;  // pixel indices staged on the stack
  int32_t pixel[kChunk];
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t m = std::min(kChunk, n - begin);
    pixelLanes(*this, x + begin, y + begin, z + begin, m, pixel);
    for (std::size_t i = 0; i < m; ++i)
      out[begin + i] = pixel[i] < 0 ? 0.f : min_range[static_cast<std::size_t>(pixel[i])];
  }
}

}  // namespace unilips::dynamics
