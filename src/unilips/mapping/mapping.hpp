#pragma once
// f_map (§3.1): pose refinement on the static points. Keyframes (every k scans or every d metres)
// are optionally registered to the static submap of their predecessors, loops are detected and
// verified between keyframes, and a pose graph (odometry + loop edges) is optimised with Ceres.
// The scans between keyframes follow by interpolating the keyframe corrections.
//
// The IMU enters as gyro rotation edges between consecutive keyframes (InertialPrior) besides
// f_pose's rotation prior; the accelerometer is not used. Not done: no re-deskewing
// with the refined poses; loops are detected once, on the refined-but-unoptimised estimate.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/core/imu.hpp"
#include "unilips/mapping/keyframe.hpp"
#include "unilips/mapping/loop_closure.hpp"
#include "unilips/mapping/pose_graph.hpp"

namespace unilips::mapping {

struct MappingConfig {
  int keyframe_every_frames = 5;  // a keyframe at least every this many scans ...
  double keyframe_every_m = 3.0;  // ... or once the ego moved this far from the last one, m
  // Scan-to-map refinement (off: with a good f_pose it moved end points by a few cm, see
  // tests/mapping): each keyframe registered to the static submap of the previous
  // refine_neighbours keyframes before the graph (false = odometry edges as given).
  bool scan_to_map = false;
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
  int inertial_edges = 0;                       // gyro rotation edges in the graph
  PoseGraphSummary graph;
  MappingTimings timings;
};

// The inertial prior of the pose graph: the gyro's rotation between consecutive keyframes, an
// edge weighted on rotation only (the accelerometer is not used). Inactive without samples or
// where they do not cover the interval.
struct InertialPrior {
  const std::vector<core::ImuSample>* imu = nullptr;  // IMU frame, log clock
  Eigen::Matrix3d R_lidar_imu = Eigen::Matrix3d::Identity();
  const std::vector<double>* frame_times = nullptr;  // log clock, one per scan
  double sigma_rad = 0.002;                          // rotation uncertainty of an edge, rad ...
  double sigma_rad_per_s = 0.001;  // ... growing with the interval (gyro bias), rad/s
};

// scans: deskewed points in the sensor frame at the frame time; moving: f_mos flags, same sizes
// (non-zero = moving, excluded; an empty vector = all static); T_world_scan_odometry: f_pose.
// Throws std::invalid_argument on mismatched sizes.
MappingResult refine(const std::vector<std::vector<Eigen::Vector3f>>& scans,
                     const std::vector<std::vector<uint8_t>>& moving,
                     const std::vector<Eigen::Isometry3d>& T_world_scan_odometry,
                     const MappingConfig& config = {}, const InertialPrior& inertial = {});

// Keyframe scan indices: the first and last scan, and every scan keyframe_every_frames after the
// previous keyframe or keyframe_every_m away from it.
std::vector<int> selectKeyframes(const std::vector<Eigen::Isometry3d>& poses,
                                 const MappingConfig& config = {});

}  // namespace unilips::mapping
