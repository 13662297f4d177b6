#pragma once
// f_map (§3.1): pose refinement on the static points. Keyframes (every k scans or every d metres)
// are optionally registered to the static submap of their predecessors, loops are detected and
// verified between keyframes, and a pose graph (odometry + loop edges) is optimised with Ceres.
// The scans between keyframes follow by interpolating the keyframe corrections.
//
// Not done: no IMU factor (the IMU enters only through f_pose's rotation prior); no re-deskewing
// with the refined poses; loops are detected once, on the refined-but-unoptimised estimate.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/mapping/keyframe.hpp"
#include "unilips/mapping/loop_closure.hpp"
#include "unilips/mapping/pose_graph.hpp"

namespace unilips::mapping {

struct MappingConfig {
  int keyframe_every_frames = 5;  // a keyframe at least every this many scans ...
  double keyframe_every_m = 3.0;  // ... or once the ego moved this far from the last one, m
  // Scan-to-map refinement: each keyframe registered to the static submap of the previous
  // refine_neighbours keyframes before the graph (false = odometry edges as given).
  bool scan_to_map = true;
  int refine_neighbours = 3;
  // Refinement starts from the odometry guess: a short schedule of distances, m.
  std::vector<double> refine_max_correspondence_m = {1.0, 0.5};
  // Edge uncertainties (standard deviations per axis): consecutive keyframes, and loops.
  double odometry_sigma_m = 0.05;
  double odometry_sigma_rad = 0.005;
  double loop_sigma_m = 0.05;
  double loop_sigma_rad = 0.002;
  RegistrationConfig registration;  // keyframe points, ICP schedule, fitness
  LoopClosureConfig loop;           // its own registration config is replaced by the one above
  PoseGraphConfig graph;
};

struct MappingTimings {    // wall seconds
  double keyframes_s = 0;  // selection, cropping, downsampling
  double refine_s = 0;     // scan-to-map refinement
  double loops_s = 0;      // candidates + verification
  double graph_s = 0;      // Ceres
  double total_s = 0;
};

struct MappingResult {
  std::vector<Eigen::Isometry3d> T_world_scan;  // refined pose T' per scan
  std::vector<int> keyframes;                   // scan index of each keyframe
  std::vector<LoopEdge> loops;                  // verified loop edges (keyframe indices)
  PoseGraphSummary graph;
  MappingTimings timings;
};

// scans: deskewed points in the sensor frame at the frame time; moving: f_mos flags, same sizes
// (non-zero = moving, excluded; an empty vector = all static); T_world_scan_odometry: f_pose.
// Throws std::invalid_argument on mismatched sizes.
MappingResult refine(const std::vector<std::vector<Eigen::Vector3f>>& scans,
                     const std::vector<std::vector<uint8_t>>& moving,
                     const std::vector<Eigen::Isometry3d>& T_world_scan_odometry,
                     const MappingConfig& config = {});

// Keyframe scan indices: the first and last scan, and every scan keyframe_every_frames after the
// previous keyframe or keyframe_every_m away from it.
std::vector<int> selectKeyframes(const std::vector<Eigen::Isometry3d>& poses,
                                 const MappingConfig& config = {});

}  // namespace unilips::mapping
