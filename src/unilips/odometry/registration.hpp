#pragma once
// Point-to-point ICP of a scan against the local voxel map: nearest neighbours among the 27
// voxels around each point, Gauss-Newton on SE(3) with a Geman-McClure kernel.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/core/voxel_hash_map.hpp"

namespace unilips::odometry {

// Road height under the sensor (sensor frame, m): the most populated 10 cm bin of z among the
// points 4-20 m away horizontally and below the sensor. NaN when there are too few.
double groundHeight(const std::vector<Eigen::Vector3f>& pts);

struct IcpConfig {
  int max_iterations = 500;
  double convergence_m = 1e-4;  // stop when the update is smaller (translation + rotation, rad)
};

struct IcpResult {
  Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
  int iterations = 0;
  std::size_t correspondences = 0;
};

// Aligns source (scan frame) to the map starting from initial; correspondences farther than
// max_correspondence_m are rejected, kernel_m is the Geman-McClure scale. Points flagged in
// on_ground (optional, one flag per source point) keep only the residual component along the
// sensor's up axis: the road constrains height, roll and pitch, not the motion along it (its
// ring pattern would otherwise pull the estimate towards standstill).
IcpResult alignPointToPoint(const std::vector<Eigen::Vector3f>& source,
                            const core::VoxelHashMap& map, const Eigen::Isometry3d& initial,
                            double max_correspondence_m, double kernel_m,
                            const IcpConfig& config = {},
                            const std::vector<uint8_t>* on_ground = nullptr);

}  // namespace unilips::odometry
