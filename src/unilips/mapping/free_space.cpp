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
  // The floor of each occupied cell (lowest over its 3x3 cells), once per cell, not per point.
  std::unordered_map<core::Voxel, float, core::VoxelHash> floor_of;
  floor_of.reserve(lowest.size());
  for (const auto& [v, z] : lowest) {
    float floor = std::numeric_limits<float>::max();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = lowest.find(v + core::Voxel(dx, dy, 0));
        if (it != lowest.end()) floor = std::min(floor, it->second);
      }
    floor_of.emplace(v, floor);
  }
  std::vector<uint8_t> ground(pts.size(), 0);
  for (std::size_t i = 0; i < pts.size(); ++i)
    ground[i] = pts[i].z() <= floor_of.at(cellOf(pts[i])) + c.ground_height_m;
  return ground;
}

// The tested (non-ground) map points grouped by square tiles of the ground plane, each with the
// bounding box of its points, so that a scan skips the tiles beyond its range band. The points
// are copied in tile order (12 bytes a point): a scan then reads them in a stream, where reading
// them through their indices missed the cache on most points.
struct Tiles {
  static constexpr double kSize = 8.0;  // tile edge, m
  std::vector<uint32_t> point;          // point indices, tile after tile
  std::vector<Eigen::Vector3f> xyz;     // their positions, m (world), same order
  std::vector<uint32_t> begin;          // per tile: first entry in `point`; one extra = size
  std::vector<Eigen::AlignedBox3d> box;
};

Tiles tilesOf(const std::vector<Eigen::Vector3f>& pts, const std::vector<uint8_t>& ground) {
  std::vector<std::pair<uint64_t, uint32_t>> keyed;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (ground[i]) continue;
    const auto tx = static_cast<int64_t>(std::floor(pts[i].x() / Tiles::kSize));
    const auto ty = static_cast<int64_t>(std::floor(pts[i].y() / Tiles::kSize));
    keyed.emplace_back(static_cast<uint64_t>(tx) << 32 ^ static_cast<uint32_t>(ty),
                       static_cast<uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  Tiles t;
  t.point.reserve(keyed.size());
  t.xyz.reserve(keyed.size());
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      t.begin.push_back(static_cast<uint32_t>(k));
      t.box.emplace_back();
    }
    t.point.push_back(keyed[k].second);
    t.xyz.push_back(pts[keyed[k].second]);
    t.box.back().extend(pts[keyed[k].second].cast<double>());
  }
  t.begin.push_back(static_cast<uint32_t>(keyed.size()));
  return t;
}

}  // namespace

FreeSpaceResult removeSeenThrough(StaticMap& map, const core::ScanSource& scans,
                                  const std::vector<Eigen::Isometry3d>& poses,
                                  const FreeSpaceConfig& c) {
  FreeSpaceResult result;
  const std::size_t n = map.points.size();
  if (n == 0 || scans.size() == 0) return result;
  const std::vector<uint8_t> ground = groundPoints(map.points, c);
  const Tiles tiles = tilesOf(map.points, ground);
  std::vector<uint16_t> conflicts(tiles.point.size(), 0);  // per entry of tiles.point
  dynamics::RangeImageConfig ric;
  ric.res_deg = c.range_image_res_deg;
  ric.neighbourhood_px = c.range_image_neighbourhood_px;
  const float lo = c.min_range_m * c.min_range_m, hi = c.max_range_m * c.max_range_m;
  // A tile whose box lies this much beyond the range band holds no point the band admits
  // (float rounding of the points' ranges is far below it), m.
  constexpr double kSlack = 0.05;
  const std::size_t stride = static_cast<std::size_t>(std::max(1, c.scan_stride));
  std::vector<std::size_t> tested;  // the scans that test
  for (std::size_t s = 0; s < scans.size(); s += stride) tested.push_back(s);
  // Range images of a block of scans in parallel, then each scan's tiles in parallel (each
  // point is counted by one task per scan: no races, and counts do not depend on the order).
  constexpr std::size_t kBlock = 8;
  std::vector<dynamics::RangeImage> images(kBlock);
  std::vector<uint32_t> near;  // tiles within a scan's range band
  for (std::size_t first = 0; first < tested.size(); first += kBlock) {
    const std::size_t last = std::min(tested.size(), first + kBlock);
    tbb::parallel_for(first, last, [&](std::size_t k) {
      core::PointCloud cloud;
      cloud.xyz = *scans.scan(tested[k]);
      images[k - first] = dynamics::buildRangeImage(cloud, ric);
    });
    for (std::size_t k = first; k < last; ++k) {
      const std::size_t s = tested[k];
      const dynamics::RangeImage& image = images[k - first];
      const Eigen::Isometry3f T_scan_world = poses[s].inverse().cast<float>();
      const Eigen::Vector3d origin = poses[s].translation();
      near.clear();
      for (std::size_t t = 0; t < tiles.box.size(); ++t) {
        const double d_min = tiles.box[t].exteriorDistance(origin);
        const double d_max = (tiles.box[t].max() - tiles.box[t].min()).norm() + d_min;
        if (d_min > c.max_range_m + kSlack || d_max < c.min_range_m - kSlack) continue;
        near.push_back(static_cast<uint32_t>(t));
      }
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, near.size(), 4), [&](const auto& r) {
        for (std::size_t q = r.begin(); q != r.end(); ++q)
          for (uint32_t e = tiles.begin[near[q]]; e < tiles.begin[near[q] + 1]; ++e) {
            const Eigen::Vector3f p = T_scan_world * tiles.xyz[e];
            const float r2 = p.squaredNorm();
            if (r2 < lo || r2 > hi) continue;
            const float range = std::sqrt(r2), seen = image.at(p);
            if (seen > range + c.margin_m + c.margin_per_m * range) ++conflicts[e];
          }
      });
    }
  }
  // Back to map order (ground points are never tested: no conflicts).
  std::vector<uint16_t> conflicts_of(n, 0);
  for (std::size_t e = 0; e < tiles.point.size(); ++e) conflicts_of[tiles.point[e]] = conflicts[e];
  // Compacted in place (a second copy of the map would double its memory).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ground[i]) ++result.tested;
    const auto observed = static_cast<float>(map.observations[i]);
    if (conflicts_of[i] >= c.min_conflicts &&
        conflicts_of[i] * std::max(1, c.scan_stride) >= c.conflict_ratio * observed) {
      ++result.removed;
      continue;
    }
    map.points[kept] = map.points[i];
    map.observations[kept] = map.observations[i];
    ++kept;
  }
  map.points.resize(kept);
  map.observations.resize(kept);
  return result;
}

}  // namespace unilips::mapping
