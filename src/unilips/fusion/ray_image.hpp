#pragma once
// The free-space test of f_IWU along the scan's own rays (ours, iwu.free_space_test: rays): a
// map point p at range d is seen through when a return's ray passes within rho_m of p and ends
// beyond it by more than margin_m + rho_m / tan(grazing), and no ray within rho_m ends at p.
// grazing is the ray's angle below the horizon (at least min_grazing_deg): a ray that grazes the
// ground runs within rho_m of the ground for rho / tan(grazing) before it hits it, so ground
// points just in front of a return are not "seen through". The min-filter image
// (spherical_image.hpp) is the conservative alternative.
#include <Eigen/Core>
#include <vector>

namespace unilips::fusion {

struct RayImageConfig {
  float res_deg = 0.2f;          // pixel of the ray lookup, deg
  float min_range_m = 1.0f;      // returns nearer than this (the car itself) are ignored, m
  float rho_m = 0.1f;            // a ray passes p when it comes this close, m
  float margin_m = 0.3f;         // ... and ends this much beyond p, m (plus the grazing term)
  float min_grazing_deg = 2.0f;  // the grazing term's smallest angle, deg
  int max_half_window_px = 3;    // pixels searched about p's direction, each way
};

class RayImage {
 public:
  RayImage(const std::vector<Eigen::Vector3f>& scan_sensor, const RayImageConfig& config);
  // True when the scan saw through p (sensor frame) by the rule above.
  bool seenThrough(const Eigen::Vector3f& p) const;

 private:
  int rowOf(float elevation) const;
  RayImageConfig c_;
  int rows_ = 0, cols_ = 0;
  float inv_res_ = 0, el_min_ = 0, res_ = 0;
  std::vector<float> range_;          // nearest return per pixel (0 = none)
  std::vector<Eigen::Vector3f> dir_;  // its unit direction
};

}  // namespace unilips::fusion
