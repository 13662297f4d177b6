#pragma once
// The LiDAR branch over a sequence (§3.1): f_pose odometry, then f_mos initial moving flags on
// scans deskewed with the odometry's own velocity. Scans are read frame by frame, once; held in
// memory are the f_mos window (2 * window + 1 scans) and at most 12 scans that the odometry has
// handed on and f_mos has not taken yet.
//
// Odd input: without an IMU (or where its samples do not cover a sweep, with a warning) the
// constant-velocity model alone is used; a scan that cannot be read or is empty is skipped with
// a warning, its pose predicted and its moving flags empty; a sudden jump in the log (missing
// frames) is bridged by scaling the constant-velocity prediction to the time gap.
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "unilips/core/scan_flags.hpp"
#include "unilips/dynamics/mos.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/odometry/odometry.hpp"

namespace unilips::pipeline {

using Progress = std::function<void(const std::string& stage, int done, int total)>;

struct LidarBranchConfig {
  odometry::OdometryConfig odometry;
  dynamics::MosConfig mos;
  bool use_imu = true;  // gyro rotation prior when the log's IMU covers the sweeps
};

struct LidarBranchResult {
  std::vector<Eigen::Isometry3d> poses;  // T_lidar0_lidar at the frame times (odometry)
  core::ScanFlags moving;                // f_mos flag per point of every scan (packed)
  std::vector<std::vector<Eigen::Vector3f>> deskewed;  // scans at their frame time (if kept)
  int frames_with_imu = 0;                             // frames whose deskew/prior used the IMU
  // Wall time, s. runLidarBranch runs f_mos beside the odometry (its own thread, a few frames
  // behind): odometry_s is the time until the odometry finished, mos_s the time f_mos took
  // after that; together they are the branch's wall time.
  double odometry_s = 0, mos_s = 0;
};

// Sweep timing of frame i: start (s, log clock), duration and the pose time within the sweep.
odometry::FrameInput frameTiming(const io::Sequence& seq, std::size_t i);

// Scan i moved to its frame time with the constant twist that the poses around it give.
core::PointCloud deskewedScan(const io::Sequence& seq, std::size_t i,
                              const std::vector<Eigen::Isometry3d>& poses);

std::vector<Eigen::Isometry3d> runOdometry(const io::Sequence& seq, const LidarBranchConfig& config,
                                           int* frames_with_imu = nullptr,
                                           const Progress& progress = {});

// Receives every scan's deskewed points in frame order (the later stages read them).
using ScanSink = std::function<void(std::size_t frame, const std::vector<Eigen::Vector3f>& points)>;

core::ScanFlags runMos(const io::Sequence& seq, const std::vector<Eigen::Isometry3d>& poses,
                       const dynamics::MosConfig& config, const Progress& progress = {},
                       const ScanSink& sink = {});

// runOdometry, then runMos, with the same results, but side by side: f_mos (on its own thread)
// takes scan i once the pose of frame i + 1 is final, so each of the two fills the cores the
// other leaves idle. keep_scans: fill result.deskewed (all scans in memory); sink: or hand each
// scan over. progress and sink may be called from the f_mos thread (never two calls at once).
// The first error of either thread is rethrown here, once both stopped.
LidarBranchResult runLidarBranch(const io::Sequence& seq, const LidarBranchConfig& config,
                                 const Progress& progress = {}, bool keep_scans = false,
                                 const ScanSink& sink = {});

}  // namespace unilips::pipeline
