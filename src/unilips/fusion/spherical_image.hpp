#pragma once
// Spherical range image of one scan in its sensor frame, for the free-space evidence of f_IWU:
// per pixel (azimuth x elevation) the smallest return range over the pixel and its neighbours,
// i.e. "every ray around this direction travelled at least this far". A point closer than that
// along its direction lies in space the scan saw through.
#include <Eigen/Core>
#include <vector>

namespace unilips::fusion {

struct SphericalImageConfig {
  float res_deg = 0.4f;      // pixel size in azimuth and elevation, deg (HDL-64 rows ~0.4 deg)
  int neighbourhood_px = 1;  // min-filter half width, px (1 = 3x3): gaps between rays stay safe
  float min_range_m = 1.0f;  // returns nearer than this (the car itself) are ignored, m
};

class SphericalImage {
 public:
  SphericalImage(const std::vector<Eigen::Vector3f>& scan_sensor, const SphericalImageConfig& c);
  // Min-filtered range at the direction of p (sensor frame), m; 0 when unknown (outside the
  // scan's vertical field of view, or no return in the neighbourhood).
  float minRangeAt(const Eigen::Vector3f& p) const;
  bool empty() const { return range_.empty(); }

 private:
  int pixelOf(const Eigen::Vector3f& p) const;  // -1 outside the rows
  int rows_ = 0, cols_ = 0;
  float inv_res_ = 0, el_min_ = 0;
  std::vector<float> range_;
};

// atan2(y, x) with an absolute error below 2e-5 rad (9th-order odd minimax polynomial of
// atan on [0, 1] with octant folding), several times faster than std::atan2.
float fastAtan2(float y, float x);

}  // namespace unilips::fusion
