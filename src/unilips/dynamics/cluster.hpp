#pragma once
// Euclidean clusters through a voxel grid: two points share a cluster when a chain of occupied
// voxels (26-connected) of size voxel_m links them. Linear time, no KD-tree.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace unilips::dynamics {

inline constexpr int32_t kNoCluster = -1;

// Cluster id per point (0..n_clusters-1), kNoCluster where use[i] == 0. use may be empty (all
// points take part).
std::vector<int32_t> voxelClusters(const std::vector<Eigen::Vector3f>& points, float voxel_m,
                                   const std::vector<uint8_t>& use, int* n_clusters = nullptr);

}  // namespace unilips::dynamics
