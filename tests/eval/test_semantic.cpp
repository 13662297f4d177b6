#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "unilips/core/labels.hpp"
#include "unilips/eval/semantic.hpp"

namespace {

using unilips::eval::computeIoU;
using unilips::eval::ConfusionMatrix;
using unilips::eval::learningMap;
namespace lbl = unilips::core::label;

void addN(ConfusionMatrix& cm, uint16_t pred, uint16_t gt, int n) {
  for (int i = 0; i < n; ++i) cm.add(pred, gt);
}

TEST(LearningMap, EveryRawGroupOfMetricsMd) {
  // 0 unlabeled: raw 0, 1, 52, 99.
  for (uint16_t id : {0, 1, 52, 99}) EXPECT_EQ(learningMap(id), 0) << id;
  EXPECT_EQ(learningMap(10), 1);
  EXPECT_EQ(learningMap(252), 1);
  EXPECT_EQ(learningMap(11), 2);
  EXPECT_EQ(learningMap(15), 3);
  EXPECT_EQ(learningMap(18), 4);
  EXPECT_EQ(learningMap(258), 4);
  for (uint16_t id : {13, 16, 20, 256, 257, 259}) EXPECT_EQ(learningMap(id), 5) << id;
  EXPECT_EQ(learningMap(30), 6);
  EXPECT_EQ(learningMap(254), 6);
  EXPECT_EQ(learningMap(31), 7);
  EXPECT_EQ(learningMap(253), 7);
  EXPECT_EQ(learningMap(32), 8);
  EXPECT_EQ(learningMap(255), 8);
  EXPECT_EQ(learningMap(40), 9);
  EXPECT_EQ(learningMap(60), 9);
  EXPECT_EQ(learningMap(44), 10);
  EXPECT_EQ(learningMap(48), 11);
  EXPECT_EQ(learningMap(49), 12);
  EXPECT_EQ(learningMap(50), 13);
  EXPECT_EQ(learningMap(51), 14);
  EXPECT_EQ(learningMap(70), 15);
  EXPECT_EQ(learningMap(71), 16);
  EXPECT_EQ(learningMap(72), 17);
  EXPECT_EQ(learningMap(80), 18);
  EXPECT_EQ(learningMap(81), 19);
  // Ids outside the SemanticKITTI table are ignored.
  for (uint16_t id : {2, 251, 260, 1000, 65535}) EXPECT_EQ(learningMap(id), 0) << id;
}

TEST(LearningMap, EveryKnownLabelMapsIntoRange) {
  for (uint16_t id : unilips::core::knownLabels()) {
    const int t = learningMap(id);
    EXPECT_GE(t, 0);
    EXPECT_LT(t, unilips::eval::kNumTrainClasses);
  }
}

TEST(TrainClassName, Names) {
  EXPECT_EQ(unilips::eval::trainClassName(0), "unlabeled");
  EXPECT_EQ(unilips::eval::trainClassName(1), "car");
  EXPECT_EQ(unilips::eval::trainClassName(9), "road");
  EXPECT_EQ(unilips::eval::trainClassName(19), "traffic-sign");
  EXPECT_EQ(unilips::eval::trainClassName(20), "invalid");
  EXPECT_EQ(unilips::eval::trainClassName(-1), "invalid");
}

TEST(ComputeIoU, HandComputedExample) {
  ConfusionMatrix cm;
  // Truth car (10): 8 predicted car, 2 predicted truck.
  addN(cm, lbl::kCar, lbl::kCar, 8);
  addN(cm, lbl::kTruck, lbl::kCar, 2);
  // Truth truck (18): 3 predicted truck, 1 predicted car.
  addN(cm, lbl::kTruck, lbl::kTruck, 3);
  addN(cm, lbl::kCar, lbl::kTruck, 1);
  // Truth road (40): 5 road, 1 lane-marking (-> road, a hit), 4 predicted unlabeled (FN).
  addN(cm, lbl::kRoad, lbl::kRoad, 5);
  addN(cm, lbl::kLaneMarking, lbl::kRoad, 1);
  addN(cm, lbl::kUnlabeled, lbl::kRoad, 4);
  // Truth sidewalk (48): 2 predicted road.
  addN(cm, lbl::kRoad, lbl::kSidewalk, 2);
  EXPECT_EQ(cm.total(), 26);
  EXPECT_EQ(cm.at(1, 1), 8);
  EXPECT_EQ(cm.at(4, 1), 2);  // rows = prediction, cols = ground truth
  EXPECT_EQ(cm.at(0, 9), 4);

  const auto r = computeIoU(cm);
  // car: TP 8, FP 1, FN 2 -> 8/11.  truck: TP 3, FP 2, FN 1 -> 3/6.
  // road: TP 6, FP 2, FN 4 -> 6/12.  sidewalk: TP 0, FP 0, FN 2 -> 0.
  EXPECT_DOUBLE_EQ(r.iou_pct[1], 100.0 * 8.0 / 11.0);
  EXPECT_DOUBLE_EQ(r.iou_pct[4], 50.0);
  EXPECT_DOUBLE_EQ(r.iou_pct[9], 50.0);
  EXPECT_DOUBLE_EQ(r.iou_pct[11], 0.0);
  EXPECT_TRUE(r.defined[11]);
  EXPECT_EQ(r.num_defined, 4);
  EXPECT_DOUBLE_EQ(r.miou_pct, (100.0 * 8.0 / 11.0 + 50.0 + 50.0 + 0.0) / 4.0);
}

TEST(ComputeIoU, AbsentClassIsUndefinedAndExcluded) {
  ConfusionMatrix cm;
  addN(cm, lbl::kCar, lbl::kCar, 10);
  addN(cm, lbl::kVegetation, lbl::kTerrain, 10);  // vegetation only predicted, terrain only truth
  const auto r = computeIoU(cm);
  EXPECT_TRUE(r.defined[1]);
  EXPECT_TRUE(r.defined[15]);
  EXPECT_TRUE(r.defined[17]);
  EXPECT_FALSE(r.defined[2]);
  EXPECT_FALSE(r.defined[0]);
  EXPECT_EQ(r.num_defined, 3);
  EXPECT_DOUBLE_EQ(r.miou_pct, 100.0 / 3.0);

  const auto empty = computeIoU(ConfusionMatrix{});
  EXPECT_EQ(empty.num_defined, 0);
  EXPECT_DOUBLE_EQ(empty.miou_pct, 0.0);
}

TEST(ComputeIoU, GroundTruthZeroIsIgnored) {
  ConfusionMatrix cm;
  addN(cm, lbl::kCar, lbl::kCar, 5);
  // Predictions on ignored truth (unlabeled, outlier, other-structure, other-object) never count.
  addN(cm, lbl::kCar, lbl::kUnlabeled, 7);
  addN(cm, lbl::kPole, lbl::kOtherStructure, 3);
  addN(cm, lbl::kRoad, lbl::kOtherObject, 3);
  addN(cm, lbl::kRoad, lbl::kOutlier, 3);
  EXPECT_EQ(cm.total(), 5);
  for (int p = 0; p < unilips::eval::kNumTrainClasses; ++p) EXPECT_EQ(cm.at(p, 0), 0);
  const auto r = computeIoU(cm);
  EXPECT_DOUBLE_EQ(r.iou_pct[1], 100.0);
  EXPECT_FALSE(r.defined[18]);  // pole predicted only on ignored points: absent
  EXPECT_EQ(r.num_defined, 1);
}

TEST(ComputeIoU, MovingCarCountsAsCar) {
  ConfusionMatrix cm;
  addN(cm, lbl::kCar, lbl::kMovingCar, 4);
  addN(cm, lbl::kMovingCar, lbl::kCar, 4);
  addN(cm, lbl::kMovingTruck, lbl::kTruck, 2);
  const auto r = computeIoU(cm);
  EXPECT_DOUBLE_EQ(r.iou_pct[1], 100.0);
  EXPECT_DOUBLE_EQ(r.iou_pct[4], 100.0);
  EXPECT_DOUBLE_EQ(r.miou_pct, 100.0);
}

TEST(ConfusionMatrix, AddLabelsUsesLowerBitsAndChecksSize) {
  ConfusionMatrix cm;
  const std::vector<uint32_t> gt{unilips::core::makeLabel(lbl::kCar, 7), lbl::kRoad, 0};
  const std::vector<uint32_t> pred{unilips::core::makeLabel(lbl::kCar, 3), lbl::kSidewalk, 10};
  cm.addLabels(pred, gt);
  EXPECT_EQ(cm.total(), 2);
  EXPECT_EQ(cm.at(1, 1), 1);
  EXPECT_EQ(cm.at(11, 9), 1);
  EXPECT_THROW(cm.addLabels({1, 2}, {1}), std::invalid_argument);
}

TEST(ConfusionMatrix, AddImagesAndMerge) {
  cv::Mat gt(4, 5, CV_16UC1, cv::Scalar(lbl::kRoad));
  cv::Mat pred = gt.clone();
  pred.at<uint16_t>(0, 0) = lbl::kSidewalk;
  gt.at<uint16_t>(3, 4) = lbl::kUnlabeled;
  ConfusionMatrix a;
  a.addImages(pred, gt);
  EXPECT_EQ(a.total(), 19);
  EXPECT_EQ(a.at(9, 9), 18);
  EXPECT_EQ(a.at(11, 9), 1);

  // A non-continuous view (ROI) is read row by row.
  ConfusionMatrix b;
  b.addImages(pred(cv::Rect(0, 0, 2, 2)), gt(cv::Rect(0, 0, 2, 2)));
  EXPECT_EQ(b.total(), 4);
  a.merge(b);
  EXPECT_EQ(a.total(), 23);
  EXPECT_EQ(a.at(11, 9), 2);

  EXPECT_THROW(a.addImages(pred, gt(cv::Rect(0, 0, 2, 2))), std::invalid_argument);
  cv::Mat wrong(4, 5, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(a.addImages(wrong, gt), std::invalid_argument);
  a.clear();
  EXPECT_EQ(a.total(), 0);
}

}  // namespace
