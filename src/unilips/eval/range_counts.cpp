// countRanges: the density metric's pass over every dense point (76 M on the 100-frame drive).
// This file is compiled with -fno-math-errno and -fno-trapping-math (CMakeLists.txt), which
// change no result but let the range loop vectorise; an AVX2 copy is picked at load time where
// the CPU has it (no fused multiply-add: the same roundings). The range is computed as
// Eigen's norm() computes it, sqrt((x^2 + y^2) + z^2) in double (test: DepthMetrics.*).
#include "unilips/eval/range_counts.hpp"

#include <algorithm>
#include <cmath>

#include "unilips/core/simd_clones.hpp"

namespace unilips::eval::detail {
namespace {

UNILIPS_AVX2_CLONES void rangesOf(const Eigen::Vector3f* p, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; ++i) {
    const double x = p[i].x(), y = p[i].y(), z = p[i].z();
    out[i] = std::sqrt(x * x + y * y + z * z);
  }
}

}  // namespace

void countRanges(const std::vector<Eigen::Vector3f>& points, const std::vector<double>& edges,
                 std::vector<std::size_t>& counts) {
  constexpr std::size_t kChunk = 512;
  double range[kChunk];
  for (std::size_t begin = 0; begin < points.size(); begin += kChunk) {
    const std::size_t m = std::min(kChunk, points.size() - begin);
    rangesOf(points.data() + begin, m, range);
    for (std::size_t i = 0; i < m; ++i) {
      const int k = binOf(edges, range[i]);
      if (k >= 0) ++counts[static_cast<std::size_t>(k)];
    }
  }
}

}  // namespace unilips::eval::detail
