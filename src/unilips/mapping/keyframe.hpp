#pragma once
// Keyframes and their registration against submaps of other keyframes, shared by the scan-to-map
// refinement and the loop verification. Registration reuses odometry::alignPointToPoint with a
// coarse-to-fine schedule of correspondence distances; ground points are registered along the
// sensor's up axis only, as in f_pose.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/core/voxel_hash_map.hpp"
#include "unilips/odometry/registration.hpp"

namespace unilips::mapping {

struct RegistrationConfig {
  double min_range_m = 3.0;     // nearer points are dropped (ego car, rack)
  double max_range_m = 80.0;    // farther points are dropped (sparse, noisy)
  double point_voxel_m = 0.25;  // keyframe points kept for submaps: one per voxel of this size
  double source_voxel_m = 1.0;  // registration source: one per voxel of this size
  double submap_voxel_m = 1.0;  // submap voxel map (nearest neighbours among 27 such voxels) ...
  std::size_t max_points_per_voxel = 40;  // ... holding at most this many points each
  // Correspondence distance of each ICP round, coarse to fine, m. The first must cover the error
  // of the initial guess (for loops: the drift, up to a few metres).
  std::vector<double> max_correspondence_m = {4.0, 2.0, 1.0, 0.5};
  double kernel_fraction = 1.0 / 9.0;  // Geman-McClure scale = fraction * distance (f_pose: 1/9)
  bool ground_as_plane = true;         // ground points constrain height, roll and pitch only
  double ground_band_m = 0.25;         // ground: within this of the road height under the sensor
  double inlier_m = 0.3;               // fitness: keyframe points with a submap point this close
  odometry::IcpConfig icp = [] {
    odometry::IcpConfig c;
    c.max_iterations = 50;  // per round
    return c;
  }();
};

struct Keyframe {
  int frame = 0;                                              // scan index
  Eigen::Isometry3d T_world = Eigen::Isometry3d::Identity();  // current estimate
  std::vector<Eigen::Vector3f> points;                        // static, sensor frame, point_voxel_m
  std::vector<Eigen::Vector3f> source;                        // subset at source_voxel_m
  std::vector<uint8_t> source_on_ground;                      // one flag per source point
};

struct Alignment {
  Eigen::Isometry3d T_map_source = Eigen::Isometry3d::Identity();
  std::size_t correspondences = 0;  // of the last ICP round
  std::size_t inliers = 0;          // source points within inlier_m of the submap after ICP
  double fitness = 0;               // inliers / source points
  double rmse_m = 0;                // RMS distance of the inliers
  int iterations = 0;               // over all rounds
};

// Keeps the static points (moving flag 0; empty flags = all static) within the range limits.
Keyframe makeKeyframe(int frame, const std::vector<Eigen::Vector3f>& scan,
                      const std::vector<uint8_t>& moving, const Eigen::Isometry3d& T_world,
                      const RegistrationConfig& config);

// Voxel map of keyframes [first, last] (clamped to the valid range) in the frame T_world_ref.
core::VoxelHashMap buildSubmap(const std::vector<Keyframe>& keyframes, int first, int last,
                               const Eigen::Isometry3d& T_world_ref,
                               const RegistrationConfig& config);

// Registers the keyframe's source points to the submap from initial (T_map_source).
Alignment alignToSubmap(const Keyframe& keyframe, const core::VoxelHashMap& submap,
                        const Eigen::Isometry3d& initial, const RegistrationConfig& config);

}  // namespace unilips::mapping
