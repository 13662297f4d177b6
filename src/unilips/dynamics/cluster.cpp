#include "unilips/dynamics/cluster.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace unilips::dynamics {
namespace {

// 21 bits per axis (+-1M voxels), enough for any scan.
uint64_t packKey(int x, int y, int z) {
  constexpr int kBias = 1 << 20;
  constexpr uint64_t kMask = (1u << 21) - 1;
  return ((static_cast<uint64_t>(x + kBias) & kMask) << 42) |
         ((static_cast<uint64_t>(y + kBias) & kMask) << 21) |
         (static_cast<uint64_t>(z + kBias) & kMask);
}

int32_t findRoot(std::vector<int32_t>& parent, int32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

std::vector<int32_t> voxelClusters(const std::vector<Eigen::Vector3f>& points, float voxel_m,
                                   const std::vector<uint8_t>& use, int* n_clusters) {
  const float inv = 1.f / voxel_m;
  std::vector<int32_t> voxel_of(points.size(), kNoCluster);
  std::vector<Eigen::Vector3i> coords;
  std::unordered_map<uint64_t, int32_t> index;
  index.reserve(points.size() / 2);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const Eigen::Vector3i v = (points[i] * inv).array().floor().cast<int>();
    const auto [it, fresh] =
        index.emplace(packKey(v.x(), v.y(), v.z()), static_cast<int32_t>(coords.size()));
    if (fresh) coords.push_back(v);
    voxel_of[i] = it->second;
  }
  std::vector<int32_t> parent(coords.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t a = 0; a < coords.size(); ++a) {
    const Eigen::Vector3i& v = coords[a];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          // Each pair once: only neighbours after this voxel in (dx, dy, dz) order.
          if (dx < 0 || (dx == 0 && (dy < 0 || (dy == 0 && dz <= 0)))) continue;
          const auto it = index.find(packKey(v.x() + dx, v.y() + dy, v.z() + dz));
          if (it == index.end()) continue;
          const int32_t ra = findRoot(parent, static_cast<int32_t>(a));
          const int32_t rb = findRoot(parent, it->second);
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
  }
  // Dense cluster ids in order of first appearance.
  std::vector<int32_t> id_of_root(coords.size(), kNoCluster);
  int32_t next = 0;
  for (std::size_t a = 0; a < coords.size(); ++a) {
    const int32_t r = findRoot(parent, static_cast<int32_t>(a));
    if (id_of_root[r] == kNoCluster) id_of_root[r] = next++;
  }
  std::vector<int32_t> cluster(points.size(), kNoCluster);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (voxel_of[i] != kNoCluster) cluster[i] = id_of_root[findRoot(parent, voxel_of[i])];
  if (n_clusters) *n_clusters = next;
  return cluster;
}

}  // namespace unilips::dynamics
