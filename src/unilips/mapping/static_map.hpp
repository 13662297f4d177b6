#pragma once
// The static map M of §3.1: the static points of all scans in the world frame, one point per
// voxel (the centroid of the points that fell in it), each remembering how many scans observed it
// (a count, 4 bytes per point: the lists of scan indices took 60 bytes per point, 0.5 GB on a
// 1000-frame log).
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/core/scan_flags.hpp"
#include "unilips/core/scan_source.hpp"

namespace unilips::mapping {

struct StaticMap {
  std::vector<Eigen::Vector3f> points;  // world frame, m
  std::vector<uint32_t> observations;   // per point: how many scans observed it
};

// scans: sensor-frame points (deskewed to the frame time); moving: f_mos flags per point
// (non-zero = moving, excluded), same sizes as scans (an empty flag vector = all static);
// poses: T_world_scan per scan. voxel_m: map resolution, finer than the 0.2 m propagation
// radius. Throws std::invalid_argument on mismatched sizes or voxel_m <= 0.
StaticMap buildStaticMap(const core::ScanSource& scans,
                         const core::ScanFlags& moving,
                         const std::vector<Eigen::Isometry3d>& poses, double voxel_m = 0.1);

}  // namespace unilips::mapping
