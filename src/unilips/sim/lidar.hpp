#pragma once
// Spinning LiDAR model: beams at fixed elevations, columns swept clockwise (seen from above)
// starting backwards (azimuth +pi), facing forward at mid-sweep, as the KITTI HDL-64E. Each
// column fires at its own time, so ego and actor motion distort the sweep as in reality.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "unilips/core/point_cloud.hpp"
#include "unilips/sim/raycaster.hpp"

namespace unilips::sim {

struct LidarConfig {
  std::string name = "hdl64";
  std::vector<float> elevations_deg;  // one per beam
  int columns = 2083;                 // firings per revolution (0.173 deg at 10 Hz)
  double rate_hz = 10;                // revolutions per second
  float min_range_m = 0.9f;
  float max_range_m = 120.f;
  float range_noise_m = 0.02f;  // 1-sigma Gaussian range noise
  float dropout = 0.005f;       // base probability that a return is lost
  float far_dropout = 0.6f;     // extra loss at max range on dark surfaces (scaled by (r/max)^2)
  int time_slices = 120;        // actor poses are updated this many times per sweep (3 deg)
  // The ego car's own body in the sensor frame (axis-aligned boxes, m): returns from it are
  // dropped, as drivers do, leaving the blind ring around the car that real scans have.
  std::vector<Eigen::AlignedBox3f> ego_body;
};

// "hdl64" (64 beams, -24.9..+2 deg, 120 m) or "longrange" (128 beams, -25..+15 deg, 250 m).
LidarConfig lidarPreset(const std::string& name);

struct Sweep {
  core::PointCloud cloud;        // sensor frame at each point's own time
  std::vector<uint32_t> labels;  // SemanticKITTI words (semantic | instance << 16)
};

// Simulates one revolution starting at t_start (s). T_body_lidar places the sensor on the ego.
Sweep simulateSweep(const World& world, RayCaster& caster, const LidarConfig& lidar,
                    const Eigen::Isometry3d& T_body_lidar, double t_start, uint64_t seed);

// Azimuth (rad) of column c and its firing time relative to the sweep start (s).
double columnAzimuth(const LidarConfig& lidar, int column);
double columnTime(const LidarConfig& lidar, int column);

}  // namespace unilips::sim
