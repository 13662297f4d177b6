// countRanges: the density metric's pass over every dense point (76 M on the 100-frame drive).
// This file is compiled with -fno-math-errno and -fno-trapping-math (CMakeLists.txt), which
// change no result but let the range and count loops vectorise; AVX2 and AVX-512 copies are
// picked at load time where the CPU has them (no fused multiply-add: the same roundings). The range
// is computed as Eigen's norm() computes it, sqrt((x^2 + y^2) + z^2) in double (test:
// DepthMetrics.*).
#include "unilips/eval/range_counts.hpp"

#include <algorithm>
#include <cmath>

#include "unilips/core/simd_clones.hpp"

namespace unilips::eval::detail {
namespace {

UNILIPS_SIMD_CLONES void rangesOf(const Eigen::Vector3f* p, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; ++i) {
    const double x = p[i].x(), y = p[i].y(), z = p[i].z();
    out[i] = std::sqrt(x * x + y * y + z * z);
  }
}

// How many of r[0, n) are >= e (NaN is not).
UNILIPS_SIMD_CLONES std::size_t countAtLeast(const double* r, std::size_t n, double e) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) count += r[i] >= e ? 1 : 0;
  return count;
}

// at_least[i] += 1 where v[i] >= e (NaN is not).
UNILIPS_SIMD_CLONES void addAtLeast(const double* v, std::size_t n, double e, int32_t* at_least) {
  for (std::size_t i = 0; i < n; ++i) at_least[i] += v[i] >= e ? 1 : 0;
}

}  // namespace

void depthBins(const float* v, std::size_t n, const std::vector<double>& edges, int32_t* bin) {
  // binOf: the number of edges <= v, less one, inside [edges.front(), edges.back()); here per
  // edge over a chunk of pixels.
  constexpr std::size_t kChunk = 512;
  alignas(32) double d[kChunk];
  alignas(32) int32_t count[kChunk];
  const double lo = edges.front(), hi = edges.back();
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t m = std::min(kChunk, n - begin);
    for (std::size_t i = 0; i < m; ++i) {
      d[i] = static_cast<double>(v[begin + i]);
      count[i] = 0;
    }
    for (const double e : edges) addAtLeast(d, m, e, count);
    for (std::size_t i = 0; i < m; ++i) {
      const float f = v[begin + i];
      const bool ok = f > 0.f && std::isfinite(f) && d[i] >= lo && d[i] < hi;
      bin[begin + i] = ok ? count[i] - 1 : -1;
    }
  }
}

void countRanges(const std::vector<Eigen::Vector3f>& points, const std::vector<double>& edges,
                 std::vector<std::size_t>& counts) {
  // Bin k holds the ranges >= edges[k] less those >= edges[k + 1], as binOf() bins them: the
  // edges increase strictly, and NaN is in no bin. Counted per edge, a loop without branches.
  constexpr std::size_t kChunk = 512;
  alignas(32) double range[kChunk];
  std::vector<std::size_t> at_least(edges.size(), 0);
  for (std::size_t begin = 0; begin < points.size(); begin += kChunk) {
    const std::size_t m = std::min(kChunk, points.size() - begin);
    rangesOf(points.data() + begin, m, range);
    for (std::size_t e = 0; e < edges.size(); ++e) at_least[e] += countAtLeast(range, m, edges[e]);
  }
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) counts[k] += at_least[k] - at_least[k + 1];
}

}  // namespace unilips::eval::detail
