#pragma once
// The map index of the fusion (core::MapIndex) and the matches of a scan against it.
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "unilips/core/map_index.hpp"

namespace unilips::fusion {

using core::MapIndex;

// The nearest map point of every point of a scan, found once and shared by the stages that
// read the same scan against the same map (accumulation, f_IWU, the per-scan outputs).
struct ScanMatches {
  struct Match {
    int index = -1;           // nearest map point within radius_m, -1 = none
    float distance_sq = 0.f;  // its squared distance, m^2 (0 where none)
  };
  float radius_m = 0.f;      // the search radius, m (+infinity: nearest at any distance)
  std::vector<Match> match;  // per scan point

  // The nearest map point within r_m <= radius_m of scan point j, -1 if none: the nearest
  // within radius_m when it lies within r_m, i.e. exactly MapIndex::nearest(p, r_m).
  int within(std::size_t j, float r_m) const {
    const Match& m = match[j];
    return m.index >= 0 && m.distance_sq <= r_m * r_m ? m.index : -1;
  }
};

// MapIndex::nearest(T_world_scan * p, radius_m) of every scan point p (sensor frame; the pose is
// applied in float, as every reader of a scan does), in parallel.
ScanMatches matchScan(const MapIndex& map, const std::vector<Eigen::Vector3f>& scan_sensor,
                      const Eigen::Isometry3f& T_world_scan, float radius_m);

}  // namespace unilips::fusion
