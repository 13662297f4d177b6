#pragma once
// Adaptive Spherical Occlusion Culling (paper §3.4, "High-quality Accumulated Depth"): every
// point of a frame, in its sensor frame, falls into a spherical bin (Δθ azimuth x Δφ elevation);
// per bin r_min is the smallest range in it, and a point is visible when
//   r <= r_min + T(r),  T(r) = base_m + alpha * r      (paper: T(r) = 1 + αr, in metres).
// The α·r term lets a surface seen at grazing incidence (road, walls along the road), whose range
// grows within one bin, survive, while a surface well behind the nearest one in the bin is
// culled. Baselines for comparison: keep everything, a fixed threshold, and a z-buffer that
// keeps one surface per bin.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace unilips::densify {

enum class CullingRule {
  none,      // keep every point
  fixed,     // r <= r_min + fixed_threshold_m
  adaptive,  // r <= r_min + base_m + alpha * r (the paper's rule)
  zbuffer,   // r <= r_min + zbuffer_epsilon_m: one surface per bin
};

// The paper gives neither Δθ, Δφ nor α: the defaults below are placeholders, to be tuned by
// measurement on the simulated benchmark (config/default.yaml carries the chosen values).
struct CullingConfig {
  CullingRule rule = CullingRule::adaptive;
  double azimuth_bin_deg = 0.2;     // Δθ, deg (about an HDL-64 azimuth step at 10 Hz)
  double elevation_bin_deg = 0.2;   // Δφ, deg (finer than the raw rings: the map is denser)
  double alpha = 0.05;              // α of T(r), m per m of range (dimensionless)
  double base_m = 1.0;              // constant term of T(r), m (the paper's 1)
  double fixed_threshold_m = 1.0;   // rule fixed: allowed depth behind r_min, m
  double zbuffer_epsilon_m = 0.05;  // rule zbuffer: allowed depth behind r_min, m
  double min_range_m = 0.5;         // points nearer than this neither occlude nor are kept, m
};

// 1 = visible, 0 = culled, one entry per point (same order). Rule none keeps every point as
// given. The other rules cull non-finite points and points nearer than min_range_m; those do
// not occlude either. Bins wrap in azimuth and span elevations -90..90 deg. Every point takes
// part in r_min (each one occludes what lies behind it); callers that must keep some points
// regardless (e.g. real returns) ignore the mask for them. Throws std::invalid_argument on a
// bin size <= 0 or > 360 deg, or a negative threshold.
std::vector<uint8_t> visibleMask(const std::vector<Eigen::Vector3f>& points_sensor,
                                 const CullingConfig& config);

// Allowed depth behind r_min at range r under `config` (+inf for rule none), m.
double cullingTolerance(const CullingConfig& config, double range_m);

}  // namespace unilips::densify
