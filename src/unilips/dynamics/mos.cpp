#include "unilips/dynamics/mos.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>

#include "unilips/core/voxel_hash_map.hpp"
#include "unilips/dynamics/cluster.hpp"

namespace unilips::dynamics {
namespace {

// Neighbour scans of `index`: index-window..index+window without index, clipped to the sequence.
std::vector<std::size_t> neighbourIndices(std::size_t index, std::size_t n, int window) {
  std::vector<std::size_t> out;
  const std::size_t w = static_cast<std::size_t>(std::max(0, window));
  const std::size_t lo = index >= w ? index - w : 0, hi = std::min(n - 1, index + w);
  for (std::size_t k = lo; k <= hi; ++k)
    if (k != index) out.push_back(k);
  return out;
}

void checkInputs(const std::vector<const core::PointCloud*>& scans,
                 const std::vector<Eigen::Isometry3d>& T_world_scan) {
  if (scans.size() != T_world_scan.size())
    throw std::invalid_argument("segmentMoving: " + std::to_string(scans.size()) + " scans but " +
                                std::to_string(T_world_scan.size()) + " poses");
  for (const auto* s : scans)
    if (!s) throw std::invalid_argument("segmentMoving: null scan");
}

// Visibility conflicts of every testable point: how many neighbours saw through it.
std::vector<uint8_t> countConflicts(const core::PointCloud& scan,
                                    const Eigen::Isometry3d& T_world_scan,
                                    const std::vector<MosNeighbour>& neighbours,
                                    const std::vector<uint8_t>& testable, const MosConfig& c) {
  std::vector<Eigen::Isometry3f> T_k_scan;
  for (const auto& nb : neighbours)
    if (nb.image && !nb.image->empty())
      T_k_scan.push_back((nb.T_world_scan.inverse() * T_world_scan).cast<float>());
  std::vector<const RangeImage*> images;
  for (const auto& nb : neighbours)
    if (nb.image && !nb.image->empty()) images.push_back(nb.image);
  std::vector<uint8_t> conflicts(scan.size(), 0);
  // Per block of points, image by image: the testable points in the image's frame, looked up
  // together (RangeImage::atMany, several at a time).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, scan.size(), 4096), [&](const auto& r) {
    std::vector<uint32_t> at;
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      if (testable[i]) at.push_back(static_cast<uint32_t>(i));
    const std::size_t m = at.size();
    std::vector<float> x(m), y(m), z(m), range(m), seen(m);
    std::vector<int> n(m, 0);
    for (std::size_t k = 0; k < images.size(); ++k) {
      for (std::size_t j = 0; j < m; ++j) {
        const Eigen::Vector3f q = T_k_scan[k] * scan.xyz[at[j]];
        x[j] = q.x(), y[j] = q.y(), z[j] = q.z();
        range[j] = q.norm();
      }
      images[k]->atMany(x.data(), y.data(), z.data(), m, seen.data());
      for (std::size_t j = 0; j < m; ++j)
        if (seen[j] > range[j] + c.free_space_margin_m + c.free_space_margin_per_m * range[j])
          ++n[j];
    }
    for (std::size_t j = 0; j < m; ++j)
      conflicts[at[j]] = static_cast<uint8_t>(std::min(n[j], 255));
  });
  return conflicts;
}

}  // namespace

RangeImageConfig rangeImageConfig(const MosConfig& config) {
  RangeImageConfig r;
  r.res_deg = config.range_image_res_deg;
  r.neighbourhood_px = config.range_image_neighbourhood_px;
  r.min_range_m = 1.0f;
  return r;
}

std::vector<uint8_t> groundMask(const core::PointCloud& scan, const Eigen::Matrix3d& R_world_scan,
                                const MosConfig& c, std::vector<float>* above_ground) {
  std::vector<uint8_t> ground(scan.size(), 0);
  if (above_ground) above_ground->assign(scan.size(), 0.f);
  if (scan.empty()) return ground;
  // Levelled coordinates: sensor origin, world axes.
  const Eigen::Matrix3f R = R_world_scan.cast<float>();
  const float half = c.max_range_m + 2 * c.ground_cell_m, inv = 1.f / c.ground_cell_m;
  const int n = 2 * static_cast<int>(std::ceil(half * inv)) + 1, mid = n / 2;
  constexpr float kNone = std::numeric_limits<float>::max();
  std::vector<float> lowest(static_cast<std::size_t>(n) * n, kNone);
  std::vector<int> cell(scan.size(), -1);
  std::vector<float> height(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f p = R * scan.xyz[i];
    const int cx = static_cast<int>(std::floor(p.x() * inv)) + mid;
    const int cy = static_cast<int>(std::floor(p.y() * inv)) + mid;
    if (cx < 1 || cy < 1 || cx >= n - 1 || cy >= n - 1) continue;
    cell[i] = cy * n + cx;
    height[i] = p.z();
    lowest[cell[i]] = std::min(lowest[cell[i]], p.z());
  }
  // Ground height of a cell: the lowest point in the 3x3 cells around it.
  std::vector<float> floor3(lowest.size(), kNone);
  for (int y = 1; y < n - 1; ++y)
    for (int x = 1; x < n - 1; ++x) {
      float m = kNone;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) m = std::min(m, lowest[(y + dy) * n + x + dx]);
      floor3[y * n + x] = m;
    }
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (cell[i] < 0) continue;
    if (height[i] <= floor3[cell[i]] + c.ground_height_m) ground[i] = 1;
    if (above_ground) (*above_ground)[i] = height[i] - floor3[cell[i]];
  }
  return ground;
}

std::vector<uint8_t> segmentMoving(const core::PointCloud& scan,
                                   const Eigen::Isometry3d& T_world_scan,
                                   const std::vector<MosNeighbour>& neighbours,
                                   const MosConfig& c) {
  std::vector<float> above_ground;
  const std::vector<uint8_t> ground = groundMask(scan, T_world_scan.linear(), c, &above_ground);
  // Non-ground points within the tested range band take part in the evidence and clusters.
  std::vector<uint8_t> testable(scan.size(), 0);
  const float lo_sq = c.min_range_m * c.min_range_m, hi_sq = c.max_range_m * c.max_range_m;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r_sq = scan.xyz[i].squaredNorm();
    testable[i] = !ground[i] && r_sq >= lo_sq && r_sq <= hi_sq;
  }
  // The evidence (itself parallel) and the clusters (serial) are independent: side by side.
  std::vector<uint8_t> conflicts;
  std::vector<int32_t> cluster;
  int n_clusters = 0;
  tbb::parallel_invoke(
      [&] { conflicts = countConflicts(scan, T_world_scan, neighbours, testable, c); },
      [&] { cluster = voxelClusters(scan.xyz, c.cluster_radius_m, testable, &n_clusters); });
  std::vector<int> seeds(n_clusters, 0), members(n_clusters, 0);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (cluster[i] == kNoCluster) continue;
    ++members[cluster[i]];
    if (conflicts[i] >= c.min_conflicts) ++seeds[cluster[i]];
  }
  std::vector<uint8_t> moving(scan.size(), 0);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const int32_t k = cluster[i];
    if (k == kNoCluster) continue;
    moving[i] = seeds[k] >= c.min_cluster_seeds &&
                static_cast<float>(seeds[k]) >= c.cluster_moving_ratio * members[k];
  }
  if (c.mover_clearance_m >= 0) {
    core::VoxelHashMap movers(c.cluster_radius_m, 8);
    for (std::size_t i = 0; i < scan.size(); ++i)
      if (moving[i]) movers.add(scan.xyz[i]);
    if (movers.numVoxels() > 0) {
      // The voxels within one voxel of a mover's: elsewhere movers.nearest finds nothing in
      // the 27 voxels it searches, so one look-up here replaces its 27.
      VoxelTable near_movers(27 * movers.numVoxels());
      for (std::size_t i = 0; i < scan.size(); ++i) {
        if (!moving[i]) continue;
        const core::Voxel v = movers.voxelOf(scan.xyz[i]);
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz)
              near_movers.emplace(packVoxel(v.x() + dx, v.y() + dy, v.z() + dz), 0);
      }
      Eigen::Vector3f q;
      double d = 0;
      for (std::size_t i = 0; i < scan.size(); ++i) {
        if (!ground[i] || !(above_ground[i] > c.mover_clearance_m)) continue;
        const core::Voxel v = movers.voxelOf(scan.xyz[i]);
        if (near_movers.find(packVoxel(v.x(), v.y(), v.z())) < 0) continue;
        if (movers.nearest(scan.xyz[i], q, d) && d <= c.cluster_radius_m) moving[i] = 1;
      }
    }
  }
  return moving;
}

std::vector<uint8_t> segmentMoving(const std::vector<const core::PointCloud*>& scans,
                                   const std::vector<Eigen::Isometry3d>& T_world_scan,
                                   std::size_t index, const MosConfig& config) {
  checkInputs(scans, T_world_scan);
  if (index >= scans.size())
    throw std::invalid_argument("segmentMoving: index " + std::to_string(index) + " of " +
                                std::to_string(scans.size()) + " scans");
  const std::vector<std::size_t> ks = neighbourIndices(index, scans.size(), config.window);
  std::vector<RangeImage> images(ks.size());
  const RangeImageConfig ric = rangeImageConfig(config);
  tbb::parallel_for(std::size_t{0}, ks.size(),
                    [&](std::size_t j) { images[j] = buildRangeImage(*scans[ks[j]], ric); });
  std::vector<MosNeighbour> neighbours;
  for (std::size_t j = 0; j < ks.size(); ++j)
    neighbours.push_back({&images[j], T_world_scan[ks[j]]});
  return segmentMoving(*scans[index], T_world_scan[index], neighbours, config);
}

std::vector<std::vector<uint8_t>> segmentMovingSequence(
    const std::vector<const core::PointCloud*>& scans,
    const std::vector<Eigen::Isometry3d>& T_world_scan, const MosConfig& config) {
  checkInputs(scans, T_world_scan);
  const RangeImageConfig ric = rangeImageConfig(config);
  const std::size_t w = static_cast<std::size_t>(std::max(0, config.window));
  // Range images of scans first..first+size-1, built as the window slides.
  std::deque<RangeImage> cache;
  std::size_t first = 0;
  std::vector<std::vector<uint8_t>> out(scans.size());
  for (std::size_t t = 0; t < scans.size(); ++t) {
    const std::size_t lo = t >= w ? t - w : 0, hi = std::min(scans.size() - 1, t + w);
    while (first < lo) {
      cache.pop_front();
      ++first;
    }
    const std::size_t have = first + cache.size();
    if (hi + 1 > have) {
      std::vector<RangeImage> fresh(hi + 1 - have);
      tbb::parallel_for(std::size_t{0}, fresh.size(),
                        [&](std::size_t j) { fresh[j] = buildRangeImage(*scans[have + j], ric); });
      for (auto& img : fresh) cache.push_back(std::move(img));
    }
    std::vector<MosNeighbour> neighbours;
    for (std::size_t k = lo; k <= hi; ++k)
      if (k != t) neighbours.push_back({&cache[k - first], T_world_scan[k]});
    out[t] = segmentMoving(*scans[t], T_world_scan[t], neighbours, config);
  }
  return out;
}

}  // namespace unilips::dynamics
