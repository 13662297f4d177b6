#pragma once
// Moving objects (§3.4): each scan is aligned to the refined static map M_refined; a point with
// no map point within `no_correspondence_m` is a moving candidate, and it is moving when at
// least `min_neighbours` other candidates lie within `neighbour_radius_m` (isolated candidates
// are noise or new static surface).
//
// Their labels: a moving point takes the moving-* twin of its own semantic label when that is a
// movable class; otherwise the most frequent movable label among its 16 nearest moving points
// within neighbour_radius_m; otherwise moving-car (ours: the commonest mover; the paper does not
// say). Bicycle and motorcycle, which have no moving-* twin, become moving-bicyclist /
// -motorcyclist.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/fusion/map_index.hpp"

namespace unilips::outputs {

struct MovingObjectsConfig {
  // Ours (the paper gives no radius for this rule): 0.15 m. With the IWU's 0.30 m the lowest
  // 0.3 m of every vehicle is "explained" by the road beneath it; on the 40-frame simulated
  // drive the MOS IoU is 67.4 % at 0.30 m, 73.5 % at 0.2, 76.6 % at 0.15, 79.3 % at 0.1 (but
  // then scan points between the 0.1 m map voxels start to look unexplained).
  double no_correspondence_m = 0.15;
  double neighbour_radius_m = 1.0;  // the paper's 1 m ...
  int min_neighbours = 2;           // ... and 2 other candidates
};

// Per point: non-zero = moving.
std::vector<uint8_t> movingObjects(const std::vector<Eigen::Vector3f>& scan_sensor,
                                   const Eigen::Isometry3d& T_world_scan,
                                   const fusion::MapIndex& refined_map,
                                   const MovingObjectsConfig& config = {});

// The second half of movingObjects: per point moving (1) when it is a candidate (non-zero in
// `candidate`) with at least min_neighbours other candidates within neighbour_radius_m. A point
// that is not finite is never moving and neighbours none.
std::vector<uint8_t> movingFromCandidates(const std::vector<Eigen::Vector3f>& scan_sensor,
                                          const std::vector<uint8_t>& candidate,
                                          const MovingObjectsConfig& config = {});

// Writes moving-* ids into `labels` (SemanticKITTI ids, one per point) for the moving points, by
// the rule above. scan_sensor gives the neighbourhoods.
void labelMovingPoints(const std::vector<Eigen::Vector3f>& scan_sensor,
                       const std::vector<uint8_t>& moving, std::vector<uint16_t>& labels,
                       const MovingObjectsConfig& config = {});

}  // namespace unilips::outputs
