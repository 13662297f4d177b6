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

// The per-scan read-outs of the pipeline from the scan's nearest map points in M (matches:
// fusion::matchScan over `map` with the scan's pose, radius at least max(correspondence_m,
// no_correspondence_m)), with `refined` the M_refined flags of M's points (M_refined's labels
// being those of its points in M):
//   propagated = scanSemantics(over M) and refined = scanSemantics(over M_refined), both with
//   *map_labels (one per point of M; left empty when map_labels is null: no semantics),
//   candidate[k] = no M_refined point within no_correspondence_m of point k (the moving
//   candidates of outputs::movingObjects),
// bit-identical to the separate queries; M_refined is searched only for the points whose
// nearest point of M is not in it. Throws std::invalid_argument on mismatched sizes, a radius
// that is negative or not finite, or matches of a smaller radius.
struct MapReadout {
  std::vector<uint16_t> propagated, refined;  // per point, SemanticKITTI id (0 = none)
  std::vector<uint8_t> candidate;             // per point, 1 = moving candidate
};
MapReadout readOffMaps(const std::vector<Eigen::Vector3f>& scan_sensor,
                       const Eigen::Isometry3d& T_world_scan, const fusion::MapIndex& map,
                       const fusion::ScanMatches& matches, const std::vector<uint8_t>& refined,
                       const std::vector<uint16_t>* map_labels, const std::vector<uint16_t>& lifted,
                       const ScanSemanticsConfig& config, double no_correspondence_m);

}  // namespace unilips::outputs
