#include "unilips/mapping/free_space.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "unilips/core/voxel_hash_map.hpp"
#include "unilips/dynamics/range_image.hpp"

namespace unilips::mapping {
namespace {

// Per map point: true when it lies within ground_height_m of the lowest map point of the 3x3
// ground cells around it (world z up).
std::vector<uint8_t> groundPoints(const std::vector<Eigen::Vector3f>& pts,
                                  const FreeSpaceConfig& c) {
  std::unordered_map<core::Voxel, float, core::VoxelHash> lowest;
  auto cellOf = [&](const Eigen::Vector3f& p) {
    return core::Voxel(static_cast<int>(std::floor(p.x() / c.ground_cell_m)),
                       static_cast<int>(std::floor(p.y() / c.ground_cell_m)), 0);
  };
  for (const auto& p : pts) {
    auto [it, fresh] = lowest.try_emplace(cellOf(p), p.z());
    if (!fresh) it->second = std::min(it->second, p.z());
  }
  std::vector<uint8_t> ground(pts.size(), 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const core::Voxel v = cellOf(pts[i]);
    float floor = std::numeric_limits<float>::max();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = lowest.find(v + core::Voxel(dx, dy, 0));
        if (it != lowest.end()) floor = std::min(floor, it->second);
      }
    ground[i] = pts[i].z() <= floor + c.ground_height_m;
  }
  return ground;
}

}  // namespace

FreeSpaceResult removeSeenThrough(StaticMap& map, const core::ScanSource& scans,
                                  const std::vector<Eigen::Isometry3d>& poses,
                                  const FreeSpaceConfig& c) {
  FreeSpaceResult result;
  const std::size_t n = map.points.size();
  if (n == 0 || scans.size() == 0) return result;
  const std::vector<uint8_t> ground = groundPoints(map.points, c);
  std::vector<uint16_t> conflicts(n, 0);
  dynamics::RangeImageConfig ric;
  ric.res_deg = c.range_image_res_deg;
  ric.neighbourhood_px = c.range_image_neighbourhood_px;
  const float lo = c.min_range_m * c.min_range_m, hi = c.max_range_m * c.max_range_m;
  for (std::size_t s = 0; s < scans.size(); s += std::max(1, c.scan_stride)) {
    core::PointCloud cloud;
    cloud.xyz = *scans.scan(s);
    const dynamics::RangeImage image = dynamics::buildRangeImage(cloud, ric);
    const Eigen::Isometry3f T_scan_world = poses[s].inverse().cast<float>();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (ground[i]) continue;
        const Eigen::Vector3f p = T_scan_world * map.points[i];
        const float r2 = p.squaredNorm();
        if (r2 < lo || r2 > hi) continue;
        const float range = std::sqrt(r2), seen = image.at(p);
        if (seen > range + c.margin_m + c.margin_per_m * range) ++conflicts[i];
      }
    });
  }
  StaticMap kept;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ground[i]) ++result.tested;
    const auto observed = static_cast<float>(map.observations[i]);
    if (conflicts[i] >= c.min_conflicts &&
        conflicts[i] * std::max(1, c.scan_stride) >= c.conflict_ratio * observed) {
      ++result.removed;
      continue;
    }
    kept.points.push_back(map.points[i]);
    kept.observations.push_back(map.observations[i]);
  }
  map = std::move(kept);
  return result;
}

}  // namespace unilips::mapping
