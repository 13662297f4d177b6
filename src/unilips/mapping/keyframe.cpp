#include "unilips/mapping/keyframe.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace unilips::mapping {

Keyframe makeKeyframe(int frame, const std::vector<Eigen::Vector3f>& scan,
                      const std::vector<uint8_t>& moving, const Eigen::Isometry3d& T_world,
                      const RegistrationConfig& config) {
  Keyframe kf;
  kf.frame = frame;
  kf.T_world = T_world;
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(scan.size());
  const double r2_min = config.min_range_m * config.min_range_m;
  const double r2_max = config.max_range_m * config.max_range_m;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!moving.empty() && moving[i]) continue;
    const double r2 = scan[i].squaredNorm();
    if (r2 >= r2_min && r2 <= r2_max) kept.push_back(scan[i]);
  }
  kf.points = core::voxelDownsample(kept, config.point_voxel_m);
  kf.source = core::voxelDownsample(kf.points, config.source_voxel_m);
  kf.source_on_ground.assign(kf.source.size(), 0);
  const double z = odometry::groundHeight(kf.points);
  if (config.ground_as_plane && std::isfinite(z))
    for (std::size_t i = 0; i < kf.source.size(); ++i)
      kf.source_on_ground[i] = std::abs(kf.source[i].z() - z) < config.ground_band_m;
  return kf;
}

core::VoxelHashMap buildSubmap(const std::vector<Keyframe>& keyframes, int first, int last,
                               const Eigen::Isometry3d& T_world_ref,
                               const RegistrationConfig& config) {
  core::VoxelHashMap map(config.submap_voxel_m, config.max_points_per_voxel);
  first = std::max(first, 0);
  last = std::min(last, static_cast<int>(keyframes.size()) - 1);
  const Eigen::Isometry3d T_ref_world = T_world_ref.inverse();
  for (int k = first; k <= last; ++k) {
    const Eigen::Isometry3f T = (T_ref_world * keyframes[k].T_world).cast<float>();
    for (const auto& p : keyframes[k].points) map.add(T * p);
  }
  return map;
}

Alignment alignToSubmap(const Keyframe& keyframe, const core::VoxelHashMap& submap,
                        const Eigen::Isometry3d& initial, const RegistrationConfig& config) {
  Alignment a;
  a.T_map_source = initial;
  const std::vector<uint8_t>* ground =
      config.ground_as_plane ? &keyframe.source_on_ground : nullptr;
  for (const double d : config.max_correspondence_m) {
    const auto icp = odometry::alignPointToPoint(keyframe.source, submap, a.T_map_source, d,
                                                 config.kernel_fraction * d, config.icp, ground);
    a.T_map_source = icp.T_map_scan;
    a.correspondences = icp.correspondences;
    a.iterations += icp.iterations;
  }
  // Fitness on the denser keyframe points, not only the registration source.
  double sq = 0;
  const Eigen::Isometry3f T = a.T_map_source.cast<float>();
  for (const auto& p : keyframe.points) {
    Eigen::Vector3f q;
    double dist = 0;
    if (submap.nearest(T * p, q, dist) && dist <= config.inlier_m) {
      ++a.inliers;
      sq += dist * dist;
    }
  }
  if (!keyframe.points.empty()) a.fitness = double(a.inliers) / keyframe.points.size();
  if (a.inliers > 0) a.rmse_m = std::sqrt(sq / a.inliers);
  return a;
}

}  // namespace unilips::mapping
