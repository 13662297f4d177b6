#include "unilips/pipeline/boxes_stage.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "unilips/core/labels.hpp"
#include "unilips/pipeline/timing.hpp"

namespace unilips::pipeline {
namespace {

core::Box3 moveBox(const core::Box3& b, const Eigen::Isometry3d& T) {
  core::Box3 out = b;
  out.centre = T * b.centre;
  const Eigen::Vector3d heading = T.linear() * Eigen::Vector3d(std::cos(b.yaw), std::sin(b.yaw), 0);
  out.yaw = std::atan2(heading.y(), heading.x());
  const Eigen::Vector3d v = T.linear() * Eigen::Vector3d(b.velocity_xy.x(), b.velocity_xy.y(), 0);
  out.velocity_xy = v.head<2>();
  return out;
}

// The moving points of every scan with their labels, for the per-frame detector.
std::vector<boxes::MovingScan> movingScans(const core::ScanSource& scans,
                                           const std::vector<Eigen::Isometry3d>& poses,
                                           const ScanValues<uint16_t>& labels,
                                           const ScanValues<uint8_t>& moving) {
  std::vector<boxes::MovingScan> out(scans.size());
  tbb::parallel_for(std::size_t{0}, scans.size(), [&](std::size_t i) {  // scans are independent
    out[i].T_world_lidar = poses[i];
    const auto scan = scans.scan(i);
    const std::vector<uint8_t> scan_moving = moving.get(i);
    const std::vector<uint16_t> scan_labels = labels.get(i);
    for (std::size_t k = 0; k < scan->size() && k < scan_moving.size(); ++k) {
      if (!scan_moving[k]) continue;
      out[i].points_sensor.push_back((*scan)[k]);
      out[i].labels.push_back(k < scan_labels.size() ? scan_labels[k] : core::label::kUnlabeled);
    }
  });
  return out;
}

// The moving ground-truth boxes of every frame that has ground truth (frame index, boxes).
std::vector<std::pair<std::size_t, std::vector<core::Box3>>> movingTruth(const io::Sequence& seq) {
  std::vector<std::pair<std::size_t, std::vector<core::Box3>>> out;
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    const auto gt = seq.boxes(i);
    if (!gt) continue;
    std::vector<core::Box3> moving;
    for (const core::Box3& b : *gt)
      if (b.moving) moving.push_back(b);
    out.emplace_back(i, std::move(moving));
  }
  return out;
}

// Scores per-frame LiDAR-frame boxes against the moving ground-truth boxes (not empty).
void score(const std::vector<std::pair<std::size_t, std::vector<core::Box3>>>& truth,
           const std::vector<std::vector<core::Box3>>& pred,
           const eval::DetectionEvalConfig& config, eval::DetectionMetrics& standard,
           eval::DetectionMetrics& paper) {
  std::vector<eval::DetectionFrame> frames;
  for (const auto& [i, gt] : truth) frames.push_back({gt, pred[i]});
  standard = eval::evaluateDetection(frames, config);
  eval::DetectionEvalConfig paper_config = eval::paperSingleThresholdConfig();
  paper_config.classes = config.classes;
  paper = eval::evaluateDetection(frames, paper_config);
}

// A spinning LiDAR sees an object when its beam sweeps past, not at the frame time: the sweep
// starts facing backwards and turns clockwise seen from above (io::sweepPointTimes), so an object
// at azimuth phi is captured -phi / (2 pi) of a sweep after the frame time (mid-sweep). Deskewing
// removes the ego's motion, not the object's: each matched detection is moved to the frame time
// with its track's velocity before the splines are fitted (not below min_speed_mps, where the
// shift is smaller than the velocity's own error).
std::vector<boxes::Track> toFrameTime(const io::Sequence& seq,
                                      const std::vector<Eigen::Isometry3d>& poses,
                                      std::vector<boxes::Track> tracks, double min_speed_mps) {
  constexpr double kPi = 3.14159265358979323846;
  for (boxes::Track& t : tracks)
    for (boxes::TrackState& s : t.states) {
      if (!s.detection || s.box.velocity_xy.norm() < min_speed_mps) continue;
      const auto f = static_cast<std::size_t>(s.frame);
      const auto sweep = seq.sweepTimes(f);
      const double period = sweep ? sweep->second - sweep->first : 0.1;
      const Eigen::Vector3d c = poses[f].inverse() * s.detection->centre;
      const double dt = -std::atan2(c.y(), c.x()) / (2 * kPi) * period;
      s.detection->centre.head<2>() -= s.box.velocity_xy * dt;
    }
  return tracks;
}

}  // namespace

std::vector<core::Box3> toLidarFrame(const std::vector<core::Box3>& boxes_world,
                                     const Eigen::Isometry3d& T_world_lidar) {
  const Eigen::Isometry3d T = T_world_lidar.inverse();
  std::vector<core::Box3> out;
  out.reserve(boxes_world.size());
  for (const core::Box3& b : boxes_world) out.push_back(moveBox(b, T));
  return out;
}

std::vector<core::Box3> toWorldFrame(const std::vector<core::Box3>& boxes_lidar,
                                     const Eigen::Isometry3d& T_world_lidar) {
  std::vector<core::Box3> out;
  out.reserve(boxes_lidar.size());
  for (const core::Box3& b : boxes_lidar) out.push_back(moveBox(b, T_world_lidar));
  return out;
}

BoxesStageResult runBoxes(const io::Sequence& seq, const core::ScanSource& scans,
                          const std::vector<Eigen::Isometry3d>& poses,
                          const ScanValues<uint16_t>& labels, const ScanValues<uint8_t>& moving,
                          const BoxesStageConfig& config, const Progress& progress) {
  BoxesStageResult r;
  if (!config.enabled) return r;
  r.ran = true;
  const std::size_t n = scans.size();
  // Per-frame cuboids: frames are independent (in parallel, in batches for the progress).
  auto t0 = Clock::now();
  const std::vector<boxes::MovingScan> movers = movingScans(scans, poses, labels, moving);
  std::vector<std::vector<core::Box3>> detections(n);
  constexpr std::size_t kBatch = 16;
  for (std::size_t b = 0; b < n; b += kBatch) {
    if (progress) progress("boxes", static_cast<int>(b), static_cast<int>(n));
    tbb::parallel_for(b, std::min(n, b + kBatch), [&](std::size_t i) {
      detections[i] = toWorldFrame(boxes::detectBoxes(movers, i, config.detect), poses[i]);
    });
  }
  if (progress) progress("boxes", static_cast<int>(n), static_cast<int>(n));
  for (const auto& d : detections) r.detections += d.size();
  r.detect_s = secondsSince(t0);

  t0 = Clock::now();
  std::vector<double> times(n);
  for (std::size_t i = 0; i < n; ++i) times[i] = seq.frameTime(i);
  std::vector<boxes::Track> tracked = boxes::trackBoxes(detections, times, config.tracker);
  r.track_s = secondsSince(t0);

  if (config.capture_time)
    tracked = toFrameTime(seq, poses, tracked, config.capture_time_min_speed_mps);
  t0 = Clock::now();
  r.tracks = config.smooth ? boxes::smoothTracks(tracked, config.smoothing) : tracked;
  r.smooth_s = secondsSince(t0);
  r.boxes_world = boxes::boxesPerFrame(r.tracks, n);
  r.boxes_lidar.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.boxes_lidar[i] = toLidarFrame(r.boxes_world[i], poses[i]);

  const auto truth = movingTruth(seq);
  r.has_scores = !truth.empty();
  if (r.has_scores) {
    score(truth, r.boxes_lidar, config.eval, r.metrics, r.metrics_6m);
    const auto raw_world = boxes::boxesPerFrame(tracked, n);
    std::vector<std::vector<core::Box3>> raw(n);
    for (std::size_t i = 0; i < n; ++i) raw[i] = toLidarFrame(raw_world[i], poses[i]);
    score(truth, raw, config.eval, r.metrics_unsmoothed, r.metrics_unsmoothed_6m);
  }
  return r;
}

}  // namespace unilips::pipeline
