#include "unilips/dynamics/cluster.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "unilips/core/hash.hpp"

namespace unilips::dynamics {
namespace {

using core::mixBits;

int32_t findRoot(std::vector<int32_t>& parent, int32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

uint64_t packVoxel(int x, int y, int z) {
  constexpr int kBias = 1 << 20;
  constexpr uint64_t kMask = (1u << 21) - 1;
  return ((static_cast<uint64_t>(x + kBias) & kMask) << 42) |
         ((static_cast<uint64_t>(y + kBias) & kMask) << 21) |
         (static_cast<uint64_t>(z + kBias) & kMask);
}

VoxelTable::VoxelTable(std::size_t expected_keys) {
  std::size_t n = 16;
  while (n < 2 * expected_keys) n *= 2;
  slots_.assign(n, Slot{0, -1});
  mask_ = n - 1;
}

std::pair<int32_t, bool> VoxelTable::emplace(uint64_t key, int32_t value) {
  if (2 * (size_ + 1) > slots_.size()) grow();
  for (uint64_t h = mixBits(key) & mask_;; h = (h + 1) & mask_) {
    Slot& s = slots_[h];
    if (s.value < 0) {
      s = Slot{key, value};
      ++size_;
      return {value, true};
    }
    if (s.key == key) return {s.value, false};
  }
}

int32_t VoxelTable::find(uint64_t key) const {
  for (uint64_t h = mixBits(key) & mask_;; h = (h + 1) & mask_) {
    const Slot& s = slots_[h];
    if (s.value < 0) return -1;
    if (s.key == key) return s.value;
  }
}

void VoxelTable::grow() {
  std::vector<Slot> old(2 * slots_.size(), Slot{0, -1});
  old.swap(slots_);
  mask_ = slots_.size() - 1;
  size_ = 0;
  for (const Slot& s : old)
    if (s.value >= 0) emplace(s.key, s.value);
}

std::vector<int32_t> voxelClusters(const std::vector<Eigen::Vector3f>& points, float voxel_m,
                                   const std::vector<uint8_t>& use, int* n_clusters) {
  const float inv = 1.f / voxel_m;
  std::vector<int32_t> voxel_of(points.size(), kNoCluster);
  std::vector<Eigen::Vector3i> coords;
  VoxelTable index(points.size() / 4);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const Eigen::Vector3i v = (points[i] * inv).array().floor().cast<int>();
    const auto [id, fresh] =
        index.emplace(packVoxel(v.x(), v.y(), v.z()), static_cast<int32_t>(coords.size()));
    if (fresh) coords.push_back(v);
    voxel_of[i] = id;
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
          const int32_t b = index.find(packVoxel(v.x() + dx, v.y() + dy, v.z() + dz));
          if (b < 0) continue;
          const int32_t ra = findRoot(parent, static_cast<int32_t>(a));
          const int32_t rb = findRoot(parent, b);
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
