#pragma once
// 3D semantics per scan (§3.4): each scan point takes the label of its map point in the
// refined, propagated map, "preserving the initial guess for points without correspondence"
// (the lifted label, possibly 0).
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/fusion/map_index.hpp"

namespace unilips::outputs {

struct ScanSemanticsConfig {
  // A scan point corresponds to the nearest map point within this distance, m (ours: the
  // accumulation radius, twice the 0.1 m map voxel).
  double correspondence_m = 0.2;
};

struct ScanSemantics {
  std::vector<uint16_t> labels;  // per point, SemanticKITTI id (0 = none)
  std::size_t from_map = 0;      // points that took their map point's label
};

// scan_sensor: deskewed points; map_labels: one per point of the index.
ScanSemantics scanSemantics(const std::vector<Eigen::Vector3f>& scan_sensor,
                            const Eigen::Isometry3d& T_world_scan, const fusion::MapIndex& map,
                            const std::vector<uint16_t>& map_labels,
                            const std::vector<uint16_t>& lifted,
                            const ScanSemanticsConfig& config = {});

}  // namespace unilips::outputs
