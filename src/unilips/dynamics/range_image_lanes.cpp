// RangeImage::atMany: RangeImage::at over arrays. This file is compiled with -fno-math-errno and
// -fno-trapping-math (CMakeLists.txt), which change no result but let the compiler turn the
// pixel loop below into SIMD code (square roots need not set errno; the division of the angle
// folding may run for lanes whose result is then discarded). The expressions are those of
// at(), with fastAtan2's own arithmetic (atan_lanes.hpp), so the values are the same (test:
// RangeImage.*).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "unilips/core/simd_clones.hpp"
#include "unilips/dynamics/atan_lanes.hpp"
#include "unilips/dynamics/range_image.hpp"

namespace unilips::dynamics {
namespace {

using detail::atan2Lanes;
using detail::kPi;

// The pixel of each point, -1 outside the image. An AVX2 copy (8 lanes) is picked at load time
// where the CPU has it: the same operations on wider registers (no fused multiply-add).
UNILIPS_AVX2_CLONES void pixelLanes(const RangeImage& img, const float* px, const float* py,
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

}  // namespace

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
