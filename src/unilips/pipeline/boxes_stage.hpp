#pragma once
// The boxes branch over a sequence (§3.4 "3D Bounding Boxes"): the moving points of every scan
// (the fusion stage's moving objects, with their moving-* labels) are clustered per 3-scan window
// into cuboids, associated over time by the Kalman tracker and refined per track by the spline
// fit; the boxes are re-sampled at every frame time, in the world frame of the refined poses and
// in each scan's LiDAR frame.
//
// With ground-truth boxes, the moving ones are scored with the nuScenes detection metrics (the
// standard thresholds and ranges, and the paper's single 6 m threshold within 250 m), for the
// spline-refined boxes and for the tracker's own boxes (the ablation without the spline).
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/core/box.hpp"
#include "unilips/core/scan_source.hpp"
#include "unilips/eval/detection.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/outputs/boxes/detect.hpp"
#include "unilips/outputs/boxes/track_smoothing.hpp"
#include "unilips/outputs/boxes/tracker.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/pipeline/scan_values.hpp"

namespace unilips::pipeline {

struct BoxesStageConfig {
  bool enabled = true;
  bool smooth = true;  // ablation off: the tracker's boxes are the output (no spline)
  // Ours: detections moved from the time the beam swept past them to the frame time with the
  // track's velocity before the splines (a spinning LiDAR sees the back of the scene up to half
  // a sweep from the frame time: 1.5 m at 30 m/s).
  bool capture_time = true;
  // ... for tracks at least this fast, m/s (walkers: the shift is below their velocity error;
  // on the urban drive the correction for all tracks cost 0.02 m ATE).
  double capture_time_min_speed_mps = 3.0;
  boxes::DetectConfig detect;
  boxes::TrackerConfig tracker;
  boxes::SmoothingConfig smoothing;
  eval::DetectionEvalConfig eval;  // nuScenes thresholds and class ranges
};

struct BoxesStageResult {
  bool ran = false;
  std::vector<boxes::Track> tracks;                  // world frame, as written
  std::vector<std::vector<core::Box3>> boxes_world;  // per frame
  std::vector<std::vector<core::Box3>> boxes_lidar;  // per frame, in that scan's LiDAR frame
  std::size_t detections = 0;                        // per-frame cuboids before tracking
  bool has_scores = false;
  eval::DetectionMetrics metrics, metrics_6m;                        // the output boxes
  eval::DetectionMetrics metrics_unsmoothed, metrics_unsmoothed_6m;  // the tracker's boxes
  double detect_s = 0, track_s = 0, smooth_s = 0;                    // wall time
};

// scans: deskewed scans in their LiDAR frames; poses: refined T'; labels: per-point class
// evidence for the boxes' classes -- the lifted labels (0 out of view; may be empty: classes by
// size); moving: the fusion stage's moving flags.
BoxesStageResult runBoxes(const io::Sequence& seq, const core::ScanSource& scans,
                          const std::vector<Eigen::Isometry3d>& poses,
                          const ScanValues<uint16_t>& labels, const ScanValues<uint8_t>& moving,
                          const BoxesStageConfig& config, const Progress& progress = {});

// Boxes of the world frame moved into the LiDAR frame of pose T_world_lidar (centre, yaw and
// velocity).
std::vector<core::Box3> toLidarFrame(const std::vector<core::Box3>& boxes_world,
                                     const Eigen::Isometry3d& T_world_lidar);
std::vector<core::Box3> toWorldFrame(const std::vector<core::Box3>& boxes_lidar,
                                     const Eigen::Isometry3d& T_world_lidar);

}  // namespace unilips::pipeline
