#pragma once
// The spherical bins of the occlusion culling (internal to the densify module): one definition
// for the culling itself, the map gather that skips blocks already hidden and the free-space
// test (RawScanBins keeps one), so all put a point in the same bin with the same range.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "unilips/outputs/densify/occlusion_culling.hpp"

namespace unilips::densify::detail {

constexpr double kPiD = 3.14159265358979323846;
constexpr float kPi = static_cast<float>(kPiD);

// atan2 from the odd polynomial of atan on [0, 1] (Abramowitz & Stegun 4.4.49, |error| < 1e-5
// rad, far below a bin) with octant folding; a few times faster than std::atan2.
inline float approxAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float big = std::max(ax, ay);
  if (big == 0.f) return 0.f;
  const float t = std::min(ax, ay) / big, s = t * t;
  float a =
      t * (0.9998660f + s * (-0.3302995f + s * (0.1801410f + s * (-0.0851330f + s * 0.0208351f))));
  if (ay > ax) a = 0.5f * kPi - a;
  if (x < 0.f) a = kPi - a;
  return y < 0.f ? -a : a;
}

// Spherical bins: azimuth columns wrap at ±180 deg, elevation rows cover -90..90 deg.
struct BinGrid {
  int cols = 0, rows = 0;
  float cols_per_rad = 0, rows_per_rad = 0;

  explicit BinGrid(const CullingConfig& c) {
    const double az = c.azimuth_bin_deg * kPiD / 180.0, el = c.elevation_bin_deg * kPiD / 180.0;
    cols = static_cast<int>(std::ceil(2.0 * kPiD / az - 1e-9));
    rows = static_cast<int>(std::ceil(kPiD / el - 1e-9));
    cols_per_rad = static_cast<float>(1.0 / az);
    rows_per_rad = static_cast<float>(1.0 / el);
  }
  std::size_t size() const { return static_cast<std::size_t>(cols) * rows; }

  uint32_t binOf(const Eigen::Vector3f& p) const {
    const float horizontal = std::sqrt(p.x() * p.x() + p.y() * p.y());
    int col = static_cast<int>((approxAtan2(p.y(), p.x()) + kPi) * cols_per_rad);
    int row = static_cast<int>((approxAtan2(p.z(), horizontal) + 0.5f * kPi) * rows_per_rad);
    if (col >= cols) col -= cols;  // +180 deg is the same column as -180 deg
    col = std::clamp(col, 0, cols - 1);
    row = std::clamp(row, 0, rows - 1);
    return static_cast<uint32_t>(row) * static_cast<uint32_t>(cols) + static_cast<uint32_t>(col);
  }

  // binOf of points[0, n) into bins[0, n): the same bins, four points at a time
  // (spherical_bins.cpp, built so that the loop vectorises). A point that is not finite gets
  // some bin in range; callers that bin only finite points replace it.
  void binsOf(const Eigen::Vector3f* points, std::size_t n, uint32_t* bins) const;
  // The same for points given by axis (x[k], y[k], z[k]), with no staging copy.
  void binsOf(const float* x, const float* y, const float* z, std::size_t n, uint32_t* bins) const;
};

}  // namespace unilips::densify::detail
