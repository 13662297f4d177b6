#include "unilips/pipeline/lidar_branch.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <deque>

#include "unilips/core/se3.hpp"
#include "unilips/io/error.hpp"
#include "unilips/odometry/deskew.hpp"
#include "unilips/pipeline/timing.hpp"

namespace unilips::pipeline {
odometry::FrameInput frameTiming(const io::Sequence& seq, std::size_t i) {
  odometry::FrameInput in;
  if (const auto sweep = seq.sweepTimes(i)) {
    in.t_start_s = sweep->first;
    in.period_s = sweep->second - sweep->first;
    in.t_ref_s = seq.frameTime(i) - sweep->first;
  }
  if (!(in.period_s > 0)) {  // no sweep times: assume 10 Hz with the pose at mid-sweep
    in.period_s = 0.1;
    in.t_ref_s = 0.05;
    in.t_start_s = seq.frameTime(i) - 0.05;
  }
  return in;
}

core::PointCloud deskewedScan(const io::Sequence& seq, std::size_t i,
                              const std::vector<Eigen::Isometry3d>& poses) {
  core::PointCloud cloud;
  try {
    cloud = seq.scan(i);
  } catch (const io::InputError&) {
    return cloud;  // skipped by the odometry already (with a warning): no points
  }
  const odometry::FrameInput t = frameTiming(seq, i);
  const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < poses.size() ? i + 1 : i;
  if (a == b) return cloud;
  // Central difference of the poses, scaled to one sweep period.
  const double dt = seq.frameTime(b) - seq.frameTime(a);
  const Eigen::Isometry3d rel = poses[a].inverse() * poses[b];
  const Eigen::Isometry3d delta =
      dt > 1e-6 ? core::expSE3(t.period_s / dt * core::logSE3(rel)) : Eigen::Isometry3d::Identity();
  cloud.xyz = odometry::deskew(cloud, delta, t.period_s, t.t_ref_s);
  return cloud;
}

std::vector<Eigen::Isometry3d> runOdometry(const io::Sequence& seq, const LidarBranchConfig& config,
                                           int* frames_with_imu, const Progress& progress) {
  odometry::Odometry odo(config.odometry);
  if (config.use_imu && !seq.imu().empty()) odo.setImu(seq.imu(), seq.T_lidar_imu());
  std::vector<Eigen::Isometry3d> poses;
  const int n = static_cast<int>(seq.numFrames());
  int with_imu = 0;
  for (int i = 0; i < n; ++i) {
    odometry::FrameInput in = frameTiming(seq, i);
    core::PointCloud cloud;
    try {
      cloud = seq.scan(i);
    } catch (const io::InputError& e) {
      // Documented policy: an unreadable or empty scan is skipped with a warning; its pose is
      // predicted and it gets no moving flags.
      spdlog::warn("skipping frame {}: {}", seq.frameName(i), e.what());
      poses.push_back(odo.skipFrame(in));
      if (progress) progress("odometry", i + 1, n);
      continue;
    }
    in.cloud = &cloud;
    const odometry::FrameResult r = odo.registerFrame(in);
    with_imu += r.used_imu;
    poses.push_back(r.T_world_lidar);
    if (progress) progress("odometry", i + 1, n);
  }
  if (config.use_imu && !seq.imu().empty() && with_imu < n)
    spdlog::warn("{}: the IMU covers {} of {} sweeps; the others use constant velocity only",
                 seq.root().string(), with_imu, n);
  const Eigen::Isometry3d T0inv =
      poses.empty() ? Eigen::Isometry3d::Identity() : poses[0].inverse();
  for (auto& p : poses) p = T0inv * p;
  if (frames_with_imu) *frames_with_imu = with_imu;
  return poses;
}

std::vector<std::vector<uint8_t>> runMos(const io::Sequence& seq,
                                         const std::vector<Eigen::Isometry3d>& poses,
                                         const dynamics::MosConfig& config,
                                         const Progress& progress, const ScanSink& sink) {
  struct Slot {
    core::PointCloud cloud;
    dynamics::RangeImage image;
  };
  const int n = static_cast<int>(seq.numFrames()), w = std::max(0, config.window);
  const dynamics::RangeImageConfig ric = dynamics::rangeImageConfig(config);
  std::deque<Slot> window;  // scans first..first + size - 1
  int first = 0;
  std::vector<std::vector<uint8_t>> flags(n);
  for (int i = 0; i < n; ++i) {
    // Slide: keep scans i - w .. i + w.
    while (first + static_cast<int>(window.size()) <= std::min(n - 1, i + w)) {
      const int k = first + static_cast<int>(window.size());
      Slot s{deskewedScan(seq, k, poses), {}};
      s.image = dynamics::buildRangeImage(s.cloud, ric);
      window.push_back(std::move(s));
    }
    while (first < i - w) {
      window.pop_front();
      ++first;
    }
    std::vector<dynamics::MosNeighbour> neighbours;
    for (int k = first; k < first + static_cast<int>(window.size()); ++k)
      if (k != i) neighbours.push_back({&window[k - first].image, poses[k]});
    flags[i] = dynamics::segmentMoving(window[i - first].cloud, poses[i], neighbours, config);
    if (sink) sink(static_cast<std::size_t>(i), window[i - first].cloud.xyz);
    if (progress) progress("mos", i + 1, n);
  }
  return flags;
}

LidarBranchResult runLidarBranch(const io::Sequence& seq, const LidarBranchConfig& config,
                                 const Progress& progress, bool keep_scans, const ScanSink& sink) {
  LidarBranchResult r;
  auto t0 = std::chrono::steady_clock::now();
  r.poses = runOdometry(seq, config, &r.frames_with_imu, progress);
  r.odometry_s = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  if (keep_scans) r.deskewed.assign(seq.numFrames(), {});
  r.moving = runMos(seq, r.poses, config.mos, progress,
                    [&](std::size_t i, const std::vector<Eigen::Vector3f>& points) {
                      if (keep_scans) r.deskewed[i] = points;
                      if (sink) sink(i, points);
                    });
  r.mos_s = secondsSince(t0);
  return r;
}

}  // namespace unilips::pipeline
