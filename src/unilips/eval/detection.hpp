#pragma once
// nuScenes 3D detection metrics (../shared/METRICS.md, "3D detection — nuScenes mAP and NDS"),
// computed as the nuScenes devkit does (detection/algo.py accumulate, calc_ap, calc_tp and
// DetectionMetrics.nd_score):
//  - Per frame: at most max_boxes_per_frame predictions (the highest scores; equal scores keep
//    the earlier box; the devkit instead rejects files with more than 500). Then per scored
//    class (labels through core::toStatic, so moving-car counts as car): boxes at a bird's-eye
//    distance from the origin >= the class range are dropped, ground truth without LiDAR
//    points (num_points <= 0) too.
//  - Per class and match threshold: all predictions of all frames in descending score (equal
//    scores: the later box first, as the devkit's sort), each matched to the closest (x, y
//    centre distance; ties: the first) unmatched ground truth of its frame and class; a match
//    when that distance is < the threshold. Precision and confidence are interpolated at the
//    101 recalls 0, 0.01, ..., 1 (numpy.interp: below the first recall the first value, above
//    the maximum recall 0). AP = mean over the recall bins 0.11 ... 1 of
//    max(precision - 0.1, 0) / 0.9. No ground truth of a class and no match give the devkit's
//    "no predictions" curve (AP 0, TP errors 1).
//  - TP errors on the tp_threshold_m curve: per match the error, its cumulative mean in
//    matching order interpolated at the 101 confidences, averaged over the bins from 0.11 up to
//    the last bin with non-zero confidence (the maximum recall); 1.0 when that is below 0.11.
//    ATE = x, y centre distance (m); ASE = 1 - IoU of the boxes with aligned centres and yaw
//    (intersection = product of the smaller sizes); AOE = |yaw difference| wrapped to [0, pi]
//    (rad, period 2 pi); AVE = |v_xy error| (m/s); AAE = 1 - accuracy of the moving attribute
//    (ground truth moving == prediction moving), or 1.0 when use_attribute_error is off.
//  - mAP = mean over classes of the mean AP over thresholds; mTP = mean over classes;
//    NDS = (5 mAP + sum over the five mTP of max(0, 1 - mTP)) / 10.
// Deviation from the devkit: it averages over its fixed 10 classes; we average over the
// configured classes with at least one ground-truth box left after filtering (a class without
// ground truth has no defined AP and is not listed in per_class; a class with ground truth but
// no predictions scores AP 0 and TP errors 1). With no such class at all: mAP 0, TP errors 1,
// NDS 0, per_class empty. With AAE off, a perfect detector scores NDS 90 % (AAE = 1 gives its
// term 0). Sums are taken in order, so values can differ from numpy's pairwise sums by a few
// ulps.
#include <cstdint>
#include <map>
#include <vector>

#include "unilips/core/box.hpp"

namespace unilips::eval {

struct DetectionEvalConfig {
  std::vector<double> match_thresholds_m = {0.5, 1.0, 2.0, 4.0};  // bird's-eye centre distance
  double tp_threshold_m = 2.0;  // m, the match threshold of the TP errors (need not be listed)
  std::vector<uint16_t> classes = {10, 18, 13, 20, 30, 31, 32};  // SemanticKITTI ids scored
  // m, per class (bird's-eye distance from the origin): nuScenes 50 m vehicles, 40 m humans and
  // two-wheelers.
  std::map<uint16_t, double> max_range_m = {{10, 50}, {13, 50}, {18, 50}, {20, 50}, {30, 40},
                                            {31, 40}, {32, 40}, {11, 40}, {15, 40}};
  double default_max_range_m = 50;   // m, classes missing from max_range_m
  int max_boxes_per_frame = 500;     // predictions kept per frame (highest scores)
  bool use_attribute_error = false;  // off: AAE reported as 1.0 (see METRICS.md)
};

// The paper's single-threshold variant: one 6 m match threshold, every class within 250 m
// (TP errors still at 2 m).
DetectionEvalConfig paperSingleThresholdConfig();

// One sample; boxes in the ego / LiDAR frame (range = bird's-eye distance from the origin).
struct DetectionFrame {
  std::vector<core::Box3> gt, pred;
};

struct ClassDetectionMetrics {
  uint16_t label = 0;                        // SemanticKITTI static id
  int num_gt = 0;                            // ground-truth boxes after filtering
  int num_pred = 0;                          // predictions after filtering
  std::map<double, double> ap_by_threshold;  // match threshold (m) -> AP in %
  double ap_pct = 0;                         // mean over the thresholds, %
  double ate_m = 1, ase = 1, aoe_rad = 1, ave_mps = 1, aae = 1;  // TP errors
};

struct DetectionMetrics {
  double map_pct = 0;                                                 // %
  double nds_pct = 0;                                                 // %
  double mate_m = 1, mase = 1, maoe_rad = 1, mave_mps = 1, maae = 1;  // means over classes
  std::vector<ClassDetectionMetrics> per_class;  // classes with ground truth, config order
};

// Throws std::invalid_argument on an empty or non-positive threshold list, a non-positive TP
// threshold or a negative max_boxes_per_frame.
DetectionMetrics evaluateDetection(const std::vector<DetectionFrame>& frames,
                                   const DetectionEvalConfig& config = {});

}  // namespace unilips::eval
