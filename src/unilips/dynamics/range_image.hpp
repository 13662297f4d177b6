#pragma once
// Spherical range image of one scan in its own sensor frame, for free-space tests: per pixel the
// nearest return within a small pixel neighbourhood ("everything this scan saw around that
// direction was at least this far"), so a query point is in the scan's free space only if all
// rays around its direction passed beyond it.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "unilips/core/point_cloud.hpp"

namespace unilips::dynamics {

struct RangeImageConfig {
  float res_deg = 0.4f;      // pixel size in azimuth and elevation, degrees
  int neighbourhood_px = 1;  // min-filter half width, pixels (1 = 3x3)
  float min_range_m = 1.0f;  // returns nearer than this are ignored, m
};

struct RangeImage {
  int rows = 0, cols = 0;
  float res_rad = 0;     // pixel size, rad
  float el_min_rad = 0;  // elevation of the lower edge of row 0, rad
  // Per pixel the min-filtered range, m; 0 where the pixel and its neighbours hold no return.
  std::vector<float> min_range;

  bool empty() const { return min_range.empty(); }
  // Min-filtered range at the direction of p (sensor frame); 0 when unknown (outside the
  // vertical field of view or no return around it).
  float at(const Eigen::Vector3f& p) const;
  // at() of the points (x[i], y[i], z[i]), i < n, into out[i]: the same values, computed
  // several points at a time (range_image_lanes.cpp). The points must be finite.
  void atMany(const float* x, const float* y, const float* z, std::size_t n, float* out) const;
};

RangeImage buildRangeImage(const core::PointCloud& scan, const RangeImageConfig& config = {});

// atan2 with an absolute error below 1e-5 rad, about 5x faster than std::atan2.
float fastAtan2(float y, float x);

}  // namespace unilips::dynamics
