#include "unilips/pipeline/lidar_branch.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "unilips/core/se3.hpp"
#include "unilips/io/error.hpp"
#include "unilips/odometry/deskew.hpp"
#include "unilips/pipeline/timing.hpp"

namespace unilips::pipeline {
namespace {

// Scan i (as read from the log; empty when unreadable) moved to its frame time with the constant
// twist that the poses around it give. poses holds every frame's slot; only i - 1..i + 1 are read.
core::PointCloud deskewWithPoses(core::PointCloud cloud, const io::Sequence& seq, std::size_t i,
                                 const std::vector<Eigen::Isometry3d>& poses) {
  if (cloud.empty()) return cloud;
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

core::PointCloud readScan(const io::Sequence& seq, std::size_t i) {
  try {
    return seq.scan(i);
  } catch (const io::InputError&) {
    return {};  // skipped by the odometry already (with a warning): no points
  }
}

// Called after each frame of the odometry: its index, its scan as read (empty when it was
// skipped) and its final pose (already in the frame of the first scan).
using FrameDone = std::function<void(std::size_t i, core::PointCloud&& raw,
                                     const Eigen::Isometry3d& T_lidar0_lidar)>;

std::vector<Eigen::Isometry3d> odometryLoop(const io::Sequence& seq,
                                            const LidarBranchConfig& config, int* frames_with_imu,
                                            const Progress& progress, const FrameDone& done) {
  odometry::Odometry odo(config.odometry);
  if (config.use_imu && !seq.imu().empty()) odo.setImu(seq.imu(), seq.T_lidar_imu());
  std::vector<Eigen::Isometry3d> poses;
  const int n = static_cast<int>(seq.numFrames());
  int with_imu = 0;
  Eigen::Isometry3d T0inv = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    odometry::FrameInput in = frameTiming(seq, i);
    core::PointCloud cloud;
    Eigen::Isometry3d pose;
    bool skipped = false;
    try {
      cloud = seq.scan(i);
    } catch (const io::InputError& e) {
      // Documented policy: an unreadable or empty scan is skipped with a warning; its pose is
      // predicted and it gets no moving flags.
      spdlog::warn("skipping frame {}: {}", seq.frameName(i), e.what());
      cloud = {};
      pose = odo.skipFrame(in);
      skipped = true;
    }
    if (!skipped) {
      in.cloud = &cloud;
      const odometry::FrameResult r = odo.registerFrame(in);
      with_imu += r.used_imu;
      pose = r.T_world_lidar;
    }
    // Poses relative to the first frame's, as soon as each is known (f_mos may be waiting).
    if (i == 0) T0inv = pose.inverse();
    poses.push_back(T0inv * pose);
    if (done) done(i, std::move(cloud), poses.back());
    if (progress) progress("odometry", i + 1, n);
  }
  if (config.use_imu && !seq.imu().empty() && with_imu < n)
    spdlog::warn("{}: the IMU covers {} of {} sweeps; the others use constant velocity only",
                 seq.root().string(), with_imu, n);
  if (frames_with_imu) *frames_with_imu = with_imu;
  return poses;
}

// f_mos over the sequence; fetch(k) gives scan k deskewed, once each, k increasing, when every
// pose that its deskew and segmentation read is final.
using ScanFetch = std::function<core::PointCloud(std::size_t k)>;

core::ScanFlags mosLoop(std::size_t frames, const std::vector<Eigen::Isometry3d>& poses,
                        const dynamics::MosConfig& config, const ScanFetch& fetch,
                        const Progress& progress, const ScanSink& sink) {
  struct Slot {
    core::PointCloud cloud;
    dynamics::RangeImage image;
  };
  const int n = static_cast<int>(frames), w = std::max(0, config.window);
  const dynamics::RangeImageConfig ric = dynamics::rangeImageConfig(config);
  std::deque<Slot> window;  // scans first..first + size - 1
  int first = 0;
  core::ScanFlags flags(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    // Slide: keep scans i - w .. i + w.
    while (first + static_cast<int>(window.size()) <= std::min(n - 1, i + w)) {
      const int k = first + static_cast<int>(window.size());
      Slot s{fetch(k), {}};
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
    flags.set(static_cast<std::size_t>(i),
              dynamics::segmentMoving(window[i - first].cloud, poses[i], neighbours, config));
    if (sink) sink(static_cast<std::size_t>(i), window[i - first].cloud.xyz);
    if (progress) progress("mos", i + 1, n);
  }
  return flags;
}

// Thrown in one thread of runLidarBranch when the other one failed (whose error is rethrown).
struct Stopped {};

// Hands the scans and poses from the odometry (this thread) to f_mos (its own thread). Scan k
// goes to f_mos once the pose of frame k + 1 is final (its deskew reads poses k - 1..k + 1; the
// window's other poses are older). The odometry waits while kMaxQueued scans are queued, so
// memory stays bounded when f_mos falls behind.
class Handoff {
 public:
  static constexpr std::size_t kMaxQueued = 12;
  explicit Handoff(std::size_t frames) : frames_(frames), poses_(frames) {}
  const std::vector<Eigen::Isometry3d>& poses() const { return poses_; }

  void put(std::size_t i, core::PointCloud&& raw, const Eigen::Isometry3d& pose) {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return raw_.size() < kMaxQueued || aborted_; });
    if (aborted_) throw Stopped{};
    poses_[i] = pose;
    raw_.push_back(std::move(raw));
    ready_ = i + 1;
    cv_.notify_all();
  }
  core::PointCloud take(std::size_t k) {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return (ready_ >= std::min(frames_, k + 2)) || aborted_; });
    if (aborted_) throw Stopped{};
    core::PointCloud raw = std::move(raw_.front());  // scan k: taken in order
    raw_.pop_front();
    cv_.notify_all();
    return raw;
  }
  void abort() {
    std::lock_guard lock(m_);
    aborted_ = true;
    cv_.notify_all();
  }

 private:
  std::size_t frames_;
  std::vector<Eigen::Isometry3d> poses_;  // slots written before ready_ passes them, then read
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<core::PointCloud> raw_;  // scans ready_ - raw_.size() .. ready_ - 1
  std::size_t ready_ = 0;             // poses 0..ready_ - 1 are final
  bool aborted_ = false;
};

}  // namespace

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
  return deskewWithPoses(readScan(seq, i), seq, i, poses);
}

std::vector<Eigen::Isometry3d> runOdometry(const io::Sequence& seq, const LidarBranchConfig& config,
                                           int* frames_with_imu, const Progress& progress) {
  return odometryLoop(seq, config, frames_with_imu, progress, {});
}

core::ScanFlags runMos(const io::Sequence& seq, const std::vector<Eigen::Isometry3d>& poses,
                       const dynamics::MosConfig& config, const Progress& progress,
                       const ScanSink& sink) {
  const auto fetch = [&](std::size_t k) { return deskewedScan(seq, k, poses); };
  return mosLoop(seq.numFrames(), poses, config, fetch, progress, sink);
}

LidarBranchResult runLidarBranch(const io::Sequence& seq, const LidarBranchConfig& config,
                                 const Progress& progress, bool keep_scans, const ScanSink& sink) {
  LidarBranchResult r;
  const std::size_t n = seq.numFrames();
  if (keep_scans) r.deskewed.assign(n, {});
  // Both threads report progress: one at a time.
  std::mutex progress_mutex;
  const Progress report = [&](const std::string& stage, int done, int total) {
    std::lock_guard lock(progress_mutex);
    if (progress) progress(stage, done, total);
  };
  Handoff handoff(n);
  std::exception_ptr mos_error;
  const auto t0 = Clock::now();
  std::thread mos([&] {
    try {
      const auto fetch = [&](std::size_t k) {
        return deskewWithPoses(handoff.take(k), seq, k, handoff.poses());
      };
      r.moving = mosLoop(n, handoff.poses(), config.mos, fetch, report,
                         [&](std::size_t i, const std::vector<Eigen::Vector3f>& points) {
                           if (keep_scans) r.deskewed[i] = points;
                           if (sink) sink(i, points);
                         });
    } catch (const Stopped&) {  // the odometry failed: its error is the one to report
    } catch (...) {
      mos_error = std::current_exception();
      handoff.abort();
    }
  });
  try {
    r.poses = odometryLoop(seq, config, &r.frames_with_imu, report,
                           [&](std::size_t i, core::PointCloud&& raw, const Eigen::Isometry3d& T) {
                             handoff.put(i, std::move(raw), T);
                           });
  } catch (const Stopped&) {  // f_mos failed first
    mos.join();
    std::rethrow_exception(mos_error);
  } catch (...) {
    handoff.abort();
    mos.join();
    throw;
  }
  r.odometry_s = secondsSince(t0);
  mos.join();
  if (mos_error) std::rethrow_exception(mos_error);
  r.mos_s = secondsSince(t0) - r.odometry_s;
  return r;
}

}  // namespace unilips::pipeline
