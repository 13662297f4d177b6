#pragma once
// f_map (§3.1): pose refinement on the static points. Keyframes (every k scans or every d metres)
// are optionally registered to the static submap of their predecessors, loops are detected and
// verified between keyframes, and a pose graph (odometry + loop edges) is optimised with Ceres.
// The scans between keyframes follow by interpolating the keyframe corrections.
//
// The IMU enters (besides f_pose's gyro rotation prior) as preintegrated gyro + accelerometer
// residuals between consecutive keyframes, with per-keyframe velocities and biases and the
// gravity direction estimated in the same graph (InertialPrior). Not done: no re-deskewing
// with the refined poses; loops are detected once, on the refined-but-unoptimised estimate.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/core/imu.hpp"
#include "unilips/core/scan_flags.hpp"
#include "unilips/core/scan_source.hpp"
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
  // With IMU residuals in the graph: f_pose registers scans to a local map, so its error between
  // keyframes a few apart is no larger than between neighbours (it does not accumulate like
  // independent increments), and an odometry edge with the same uncertainty joins every pair of
  // keyframes up to this many apart. Without it the IMU residuals (whose errors do accumulate:
  // velocity, bias, gravity) outweigh f_pose's shape and the refined ATE got worse than f_pose's
  // (tests/mapping/test_mapping_imu.cpp). Drift still accumulates over longer spans. Without
  // the IMU the graph keeps neighbour edges only (so a loop redistributes any drift). 1 = off.
  int odometry_span_keyframes = 8;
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
  int inertial_edges = 0;                       // IMU preintegration residuals in the graph
  InertialStates inertial;                      // estimated velocities, biases, gravity
  PoseGraphSummary graph;
  MappingTimings timings;
};

// The inertial prior of the pose graph: IMU preintegration residuals between consecutive
// keyframes (Forster et al. T-RO 2017; imu_preintegration.hpp, inertial_factor.hpp) with a
// velocity and a gyro/accelerometer bias per keyframe (bias random walk between them) and the
// gravity direction of the world (the first LiDAR frame, not necessarily level). Gravity starts
// from the mean accelerometer reading over the first gravity_init_window_s seconds, rotated into
// the world by the first keyframe's pose and T_lidar_imu, and is then refined as a 2-DoF unit
// vector (magnitude core::kGravity_m_s2) unless estimate_gravity is off; velocities start from
// finite differences of the odometry, biases from zero. Inactive without samples; an interval
// the samples do not cover gets no residual. Accelerometer samples are specific force (gravity
// included), as both the simulator and the KITTI OXTS ax/ay/az provide them.
struct InertialPrior {
  const std::vector<core::ImuSample>* imu = nullptr;  // IMU frame, log clock
  // IMU -> LiDAR: rotation and lever arm (the IMU origin in the LiDAR frame, m).
  Eigen::Isometry3d T_lidar_imu = Eigen::Isometry3d::Identity();
  const std::vector<double>* frame_times = nullptr;  // log clock, one per scan
  ImuNoiseModel noise;  // defaults: the simulator's IMU (src/unilips/sim/imu.hpp)
  InertialFloor floor;  // model error added to every preintegration
  bool estimate_gravity = true;
  double gravity_init_window_s = 0.5;    // accelerometer mean for the initial gravity, s
  double bias_prior_gyro_rad_s = 0.005;  // prior on the first bias (around zero), 1 sigma
  double bias_prior_accel_m_s2 = 0.2;
};

// scans: deskewed points in the sensor frame at the frame time; moving: f_mos flags, same sizes
// (non-zero = moving, excluded; an empty vector = all static); T_world_scan_odometry: f_pose.
// Throws std::invalid_argument on mismatched sizes.
MappingResult refine(const core::ScanSource& scans, const core::ScanFlags& moving,
                     const std::vector<Eigen::Isometry3d>& T_world_scan_odometry,
                     const MappingConfig& config = {}, const InertialPrior& inertial = {});

// Keyframe scan indices: the first and last scan, and every scan keyframe_every_frames after the
// previous keyframe or keyframe_every_m away from it.
std::vector<int> selectKeyframes(const std::vector<Eigen::Isometry3d>& poses,
                                 const MappingConfig& config = {});

}  // namespace unilips::mapping
