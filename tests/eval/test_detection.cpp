// nuScenes detection metrics against hand-computed values (the devkit's accumulate / calc_ap /
// calc_tp / nd_score).
#include <gtest/gtest.h>

#include <cmath>

#include "unilips/core/labels.hpp"
#include "unilips/eval/detection.hpp"

namespace unilips::eval {
namespace {
namespace label = core::label;

core::Box3 box(uint16_t cls, double x, double y, double score = 1, int num_points = 10) {
  core::Box3 b;
  b.centre = Eigen::Vector3d(x, y, -0.5);
  b.size_lwh = Eigen::Vector3d(4.5, 1.8, 1.5);
  b.yaw = 0.4;
  b.velocity_xy = Eigen::Vector2d(3, 1);
  b.label = cls;
  b.score = score;
  b.num_points = num_points;
  b.moving = true;
  return b;
}

TEST(DetectionMetrics, PerfectPrediction) {
  const core::Box3 gt = box(label::kCar, 10, 5);
  const std::vector<DetectionFrame> frames = {{{gt}, {box(label::kCar, 10, 5, 0.9)}}};
  const DetectionMetrics m = evaluateDetection(frames);
  ASSERT_EQ(m.per_class.size(), 1u);
  const ClassDetectionMetrics& c = m.per_class[0];
  EXPECT_EQ(c.label, label::kCar);
  EXPECT_EQ(c.num_gt, 1);
  ASSERT_EQ(c.ap_by_threshold.size(), 4u);
  for (const auto& [t, ap] : c.ap_by_threshold) EXPECT_NEAR(ap, 100, 1e-9) << t;
  EXPECT_NEAR(m.map_pct, 100, 1e-9);
  EXPECT_NEAR(m.mate_m, 0, 1e-12);
  EXPECT_NEAR(m.mase, 0, 1e-12);
  EXPECT_NEAR(m.maoe_rad, 0, 1e-12);
  EXPECT_NEAR(m.mave_mps, 0, 1e-12);
  EXPECT_EQ(m.maae, 1.0);  // attribute error off: reported as 1
  // NDS = (5 * 1 + (1 - 0) * 4 + max(0, 1 - 1)) / 10 = 0.9.
  EXPECT_NEAR(m.nds_pct, 90, 1e-9);

  DetectionEvalConfig cfg;
  cfg.use_attribute_error = true;  // moving == moving: AAE 0, NDS (5 + 5) / 10
  const DetectionMetrics a = evaluateDetection(frames, cfg);
  EXPECT_NEAR(a.maae, 0, 1e-12);
  EXPECT_NEAR(a.nds_pct, 100, 1e-9);
}

// Frame 0: GT A at (10, 0); p1 (score 0.9) 0.3 m from A, p2 (0.8) 0.1 m from A. Frame 1: GT B
// at (20, 0); p3 (0.7) 0.2 m from B. Descending score: p1 takes A, p2 finds no unmatched GT (FP,
// although closer to A), p3 takes B, at every threshold.
//   tp = 1 1 2, fp = 0 1 1 -> precision 1, 1/2, 2/3 at recall 1/2, 1/2, 1.
// Interpolated at r = 0, 0.01, ..., 1 (numpy.interp takes the last of equal recalls):
//   r < 0.5: 1;  r = 0.5: 0.5;  0.5 < r <= 1: 0.5 + (r - 0.5) / 3.
// AP = sum over bins 11..100 of max(p - 0.1, 0) / 90 / 0.9:
//   bins 11..49: 39 * 0.9 = 35.1;  bin 50: 0.4;  bins 50+k, k = 1..50: 0.4 + k / 300, sum
//   20 + 1275 / 300 = 24.25.  AP = 59.75 / 81.
// ATE: confidences interpolated the same way: 0.9 (r < 0.5), 0.8 (r = 0.5), then linear to 0.7
// at r = 1. Cumulative mean of the match errors 0.3, 0.25 at confidences 0.9, 0.7, so
// error(conf) = 0.25 + (conf - 0.7) / 4: bins 11..49: 39 * 0.3 = 11.7; bin 50: 0.275; bins
// 50+k: 0.275 - 0.0005 k, sum 13.75 - 0.6375 = 13.1125. ATE = 25.0875 / 90 = 0.27875.
TEST(DetectionMetrics, HandComputedAveragePrecision) {
  const std::vector<DetectionFrame> frames = {
      {{box(label::kCar, 10, 0)}, {box(label::kCar, 10.3, 0, 0.9), box(label::kCar, 10.1, 0, 0.8)}},
      {{box(label::kCar, 20, 0)}, {box(label::kCar, 20, 0.2, 0.7)}}};
  const DetectionMetrics m = evaluateDetection(frames);
  ASSERT_EQ(m.per_class.size(), 1u);
  const ClassDetectionMetrics& c = m.per_class[0];
  EXPECT_EQ(c.num_gt, 2);
  EXPECT_EQ(c.num_pred, 3);
  for (const auto& [t, ap] : c.ap_by_threshold) EXPECT_NEAR(ap, 100 * 59.75 / 81, 1e-9) << t;
  EXPECT_NEAR(m.map_pct, 100 * 59.75 / 81, 1e-9);
  EXPECT_NEAR(c.ate_m, 0.27875, 1e-9);
  EXPECT_NEAR(c.ase, 0, 1e-12);
  EXPECT_NEAR(c.aoe_rad, 0, 1e-12);
}

TEST(DetectionMetrics, TruePositiveErrorsForAKnownOffset) {
  core::Box3 gt = box(label::kCar, 10, 0);
  gt.size_lwh = Eigen::Vector3d(4, 2, 1.5);
  gt.yaw = 3.0;
  gt.velocity_xy = Eigen::Vector2d(5, 0);
  core::Box3 pred = gt;
  pred.centre += Eigen::Vector3d(0.6, 0.8, 0.3);  // 1 m in x, y (z is ignored)
  pred.size_lwh = Eigen::Vector3d(3, 2.5, 1.2);
  pred.yaw = -3.0;  // 6 rad apart = 2 pi - 6 the short way
  pred.velocity_xy = Eigen::Vector2d(4, 3);
  pred.moving = false;
  pred.score = 0.6;
  DetectionEvalConfig cfg;
  cfg.match_thresholds_m = {2.0, 4.0};
  cfg.use_attribute_error = true;
  const DetectionMetrics m = evaluateDetection({{{gt}, {pred}}}, cfg);
  ASSERT_EQ(m.per_class.size(), 1u);
  const ClassDetectionMetrics& c = m.per_class[0];
  EXPECT_NEAR(c.ap_pct, 100, 1e-9);
  EXPECT_NEAR(c.ate_m, 1.0, 1e-12);
  // Aligned IoU: intersection 3 * 2 * 1.2 = 7.2, volumes 12 and 9, union 13.8.
  EXPECT_NEAR(c.ase, 1 - 7.2 / 13.8, 1e-12);
  EXPECT_NEAR(c.aoe_rad, 2 * M_PI - 6.0, 1e-12);
  EXPECT_NEAR(c.ave_mps, std::sqrt(10.0), 1e-12);  // (-1, 3)
  EXPECT_NEAR(c.aae, 1.0, 1e-12);                  // moving vs not moving
  EXPECT_NEAR(m.mase, c.ase, 1e-15);
}

TEST(DetectionMetrics, ApDependsOnTheThreshold) {
  // 1.5 m off: a match at 2 and 4 m only. mAP = 50; NDS = (5 * 0.5 + 0 (ATE 1.5) + 1 + 1 + 1 +
  // 0 (AAE off)) / 10 = 0.55.
  const DetectionMetrics m =
      evaluateDetection({{{box(label::kCar, 10, 0)}, {box(label::kCar, 11.5, 0, 0.5)}}});
  ASSERT_EQ(m.per_class.size(), 1u);
  const std::map<double, double>& ap = m.per_class[0].ap_by_threshold;
  EXPECT_NEAR(ap.at(0.5), 0, 1e-12);
  EXPECT_NEAR(ap.at(1.0), 0, 1e-12);
  EXPECT_NEAR(ap.at(2.0), 100, 1e-9);
  EXPECT_NEAR(ap.at(4.0), 100, 1e-9);
  EXPECT_NEAR(m.map_pct, 50, 1e-9);
  EXPECT_NEAR(m.mate_m, 1.5, 1e-12);
  EXPECT_NEAR(m.nds_pct, 55, 1e-9);
}

TEST(DetectionMetrics, RangeFilterPerClass) {
  DetectionFrame f;
  f.gt = {box(label::kCar, 10, 0),   box(label::kCar, 60, 0),    box(label::kCar, 50, 0),
          box(label::kCar, 0, 49.9), box(label::kPerson, 30, 0), box(label::kPerson, 0, 45)};
  f.pred = {box(label::kCar, 10, 0, 0.8), box(label::kCar, 0, 49.9, 0.7),
            box(label::kCar, 0, 70, 0.99),  // beyond 50 m: dropped, not a false positive
            box(label::kPerson, 30, 0, 0.6)};
  const DetectionMetrics m = evaluateDetection({f});
  ASSERT_EQ(m.per_class.size(), 2u);
  EXPECT_EQ(m.per_class[0].label, label::kCar);
  EXPECT_EQ(m.per_class[0].num_gt, 2);  // 60 m and exactly 50 m are out (distance < range)
  EXPECT_EQ(m.per_class[0].num_pred, 2);
  EXPECT_NEAR(m.per_class[0].ap_pct, 100, 1e-9);
  EXPECT_EQ(m.per_class[1].label, label::kPerson);
  EXPECT_EQ(m.per_class[1].num_gt, 1);  // 45 m is beyond the 40 m of people
  EXPECT_NEAR(m.per_class[1].ap_pct, 100, 1e-9);
}

TEST(DetectionMetrics, GroundTruthWithoutPointsIsDropped) {
  // GT B has no points: not a positive, and the prediction on it (score 0.5) is a false
  // positive. tp = 1 1, fp = 0 1, recall 1 1, precision 1 1/2: bins below recall 1 read 1, the
  // bin at 1 reads 0.5 (last of the equal recalls). AP = (89 * 0.9 + 0.4) / 81 = 80.5 / 81.
  DetectionFrame f;
  f.gt = {box(label::kCar, 10, 0, 1, 5), box(label::kCar, 25, 0, 1, 0),
          box(label::kCar, 35, 0, 1, 0)};
  f.pred = {box(label::kCar, 10, 0, 0.9), box(label::kCar, 25, 0, 0.5)};
  const DetectionMetrics m = evaluateDetection({f});
  ASSERT_EQ(m.per_class.size(), 1u);
  EXPECT_EQ(m.per_class[0].num_gt, 1);
  EXPECT_NEAR(m.per_class[0].ap_pct, 100 * 80.5 / 81, 1e-9);
}

TEST(DetectionMetrics, ClassWithoutGroundTruthIsNotAveraged) {
  DetectionFrame f;
  f.gt = {box(label::kCar, 10, 0)};
  f.pred = {box(label::kCar, 10, 0, 0.9), box(label::kTruck, 5, 5, 0.8)};
  const DetectionMetrics m = evaluateDetection({f});
  ASSERT_EQ(m.per_class.size(), 1u);  // the truck has no ground truth: no AP
  EXPECT_NEAR(m.map_pct, 100, 1e-9);

  // A class with ground truth but no prediction scores AP 0 and TP errors 1.
  f.gt.push_back(box(label::kPerson, 8, 2));
  const DetectionMetrics p = evaluateDetection({f});
  ASSERT_EQ(p.per_class.size(), 2u);
  EXPECT_EQ(p.per_class[1].label, label::kPerson);
  EXPECT_EQ(p.per_class[1].ap_pct, 0);
  EXPECT_EQ(p.per_class[1].ate_m, 1);
  EXPECT_NEAR(p.map_pct, 50, 1e-9);
  EXPECT_NEAR(p.mate_m, 0.5, 1e-12);
  // NDS = (5 * 0.5 + 0.5 + 0.5 + 0.5 + 0.5 + 0) / 10.
  EXPECT_NEAR(p.nds_pct, 45, 1e-9);

  EXPECT_TRUE(evaluateDetection({}).per_class.empty());
  EXPECT_EQ(evaluateDetection({}).nds_pct, 0);
}

TEST(DetectionMetrics, MovingLabelsCountAsTheirClass) {
  const std::vector<DetectionFrame> frames = {
      {{box(label::kMovingCar, 10, 0)}, {box(label::kCar, 10, 0, 0.9)}}};
  const DetectionMetrics m = evaluateDetection(frames);
  ASSERT_EQ(m.per_class.size(), 1u);
  EXPECT_NEAR(m.map_pct, 100, 1e-9);
}

TEST(DetectionMetrics, AtMostMaxBoxesPerFrame) {
  // A false positive (0.9) above the true positive (0.5): tp = 0 1, fp = 1 1, precision 0, 1/2
  // at recall 0, 1 -> p(r) = r / 2; AP = sum_{i=21..100} (0.005 i - 0.1) / 81 = 16.2 / 81 = 0.2.
  const std::vector<DetectionFrame> frames = {
      {{box(label::kCar, 10, 0)}, {box(label::kCar, 30, 0, 0.9), box(label::kCar, 10, 0, 0.5)}}};
  EXPECT_NEAR(evaluateDetection(frames).map_pct, 20, 1e-9);
  DetectionEvalConfig cfg;
  cfg.max_boxes_per_frame = 1;  // keeps only the false positive
  EXPECT_NEAR(evaluateDetection(frames, cfg).map_pct, 0, 1e-12);
}

TEST(DetectionMetrics, PaperSingleThresholdVariant) {
  // 200 m away and 5 m off: outside the default 50 m, a match at the paper's 6 m within 250 m.
  const std::vector<DetectionFrame> frames = {
      {{box(label::kCar, 200, 0)}, {box(label::kCar, 204, 3, 0.7)}}};
  EXPECT_TRUE(evaluateDetection(frames).per_class.empty());
  const DetectionEvalConfig paper = paperSingleThresholdConfig();
  const DetectionMetrics m = evaluateDetection(frames, paper);
  ASSERT_EQ(m.per_class.size(), 1u);
  ASSERT_EQ(m.per_class[0].ap_by_threshold.size(), 1u);
  EXPECT_NEAR(m.per_class[0].ap_by_threshold.at(6.0), 100, 1e-9);
  EXPECT_NEAR(m.map_pct, 100, 1e-9);
  EXPECT_EQ(m.mate_m, 1.0);  // TP errors at 2 m: no match there
}

TEST(DetectionMetrics, RejectsBadConfig) {
  DetectionEvalConfig cfg;
  cfg.match_thresholds_m.clear();
  EXPECT_THROW(evaluateDetection({}, cfg), std::invalid_argument);
  cfg.match_thresholds_m = {0.0};
  EXPECT_THROW(evaluateDetection({}, cfg), std::invalid_argument);
  cfg = {};
  cfg.tp_threshold_m = -1;
  EXPECT_THROW(evaluateDetection({}, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace unilips::eval
