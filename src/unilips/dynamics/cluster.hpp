#pragma once
// Euclidean clusters through a voxel grid: two points share a cluster when a chain of occupied
// voxels (26-connected) of size voxel_m links them. Linear time, no KD-tree.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace unilips::dynamics {

inline constexpr int32_t kNoCluster = -1;

// Cluster id per point (0..n_clusters-1), kNoCluster where use[i] == 0. use may be empty (all
// points take part).
std::vector<int32_t> voxelClusters(const std::vector<Eigen::Vector3f>& points, float voxel_m,
                                   const std::vector<uint8_t>& use, int* n_clusters = nullptr);

// Voxel coordinates packed into 63 bits, 21 per axis (+-2^20 voxels; coordinates beyond wrap).
uint64_t packVoxel(int x, int y, int z);

// Flat hash map from packed voxel keys to non-negative int32 values (open addressing, linear
// probing, power-of-two size kept at most half full): the per-scan voxel loops' replacement for
// std::unordered_map, one cache line per lookup instead of a node chase.
class VoxelTable {
 public:
  explicit VoxelTable(std::size_t expected_keys = 16);
  // The value stored for key, after storing `value` when the key was absent; second: inserted.
  std::pair<int32_t, bool> emplace(uint64_t key, int32_t value);
  int32_t find(uint64_t key) const;  // the value, -1 when absent
  std::size_t size() const { return size_; }

 private:
  void grow();
  struct Slot {
    uint64_t key;
    int32_t value;  // -1 = free
  };
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  uint64_t mask_ = 0;
};

}  // namespace unilips::dynamics
