#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "unilips/core/labels.hpp"
#include "unilips/eval/semantic.hpp"
#include "unilips/sim/segmenter.hpp"

namespace {

namespace lbl = unilips::core::label;
using unilips::sim::SegmenterConfig;
using unilips::sim::simulateSegmenter;

// Pixel mIoU bands of the default error model on the synthetic street below (confusion matrix
// pooled over kSeeds seeds, like the frames of a sequence).
// The default (strength 1) band brackets the paper's f_seg accuracy (59.4 % point mIoU on
// SemanticKITTI, Table "Pseudo Labels SOTA Comparison"), so that lifted labels land near it.
constexpr double kBand05Lo = 68.0, kBand05Hi = 85.0;  // strength 0.5
constexpr double kBand10Lo = 55.0, kBand10Hi = 65.0;  // strength 1 (default)
constexpr double kBand15Lo = 40.0, kBand15Hi = 52.0;  // strength 1.5
constexpr int kSeeds = 8;

struct Scene {
  cv::Mat labels, instances;
};

// A KITTI-like street (1242x375): sky, buildings, trees, road with lane markings, sidewalks,
// parking, terrain, fence, parked and moving cars, a truck, people, poles and signs.
Scene makeStreet() {
  const int w = 1242, h = 375;
  Scene s{cv::Mat(h, w, CV_16UC1, cv::Scalar(lbl::kUnlabeled)),
          cv::Mat(h, w, CV_16UC1, cv::Scalar(0))};
  const auto poly = [&](std::vector<cv::Point> p, uint16_t l, uint16_t inst = 0) {
    cv::fillConvexPoly(s.labels, p, cv::Scalar(l));
    cv::fillConvexPoly(s.instances, p, cv::Scalar(inst));
  };
  const auto rect = [&](int x, int y, int rw, int rh, uint16_t l, uint16_t inst = 0) {
    poly({{x, y}, {x + rw - 1, y}, {x + rw - 1, y + rh - 1}, {x, y + rh - 1}}, l, inst);
  };
  const auto ellipse = [&](int x, int y, int ax, int ay, uint16_t l) {
    cv::ellipse(s.labels, cv::Point(x, y), cv::Size(ax, ay), 0, 0, 360, cv::Scalar(l), cv::FILLED);
    cv::ellipse(s.instances, cv::Point(x, y), cv::Size(ax, ay), 0, 0, 360, cv::Scalar(0),
                cv::FILLED);
  };
  // Buildings: near blocks on both sides, distant ones in the middle.
  const int tops[] = {40, 70, 25, 90, 55, 110, 120, 115, 60, 35, 80, 45};
  for (int b = 0; b < 12; ++b) {
    const int x0 = b * 104, x1 = x0 + 100;
    const bool far = x0 > 480 && x1 < 780;
    rect(x0, tops[b], x1 - x0 + 4, (far ? 180 : 200) - tops[b], lbl::kBuilding);
  }
  // Ground: terrain everywhere, then sidewalks, parking and road on top.
  rect(0, 175, w, h - 175, lbl::kTerrain);
  poly({{560, 175}, {590, 175}, {150, h}, {0, h}, {0, 300}}, lbl::kSidewalk);
  poly({{650, 175}, {700, 175}, {w, 250}, {w, h}, {1100, h}}, lbl::kSidewalk);
  poly({{650, 175}, {672, 175}, {w, 330}, {w, h}, {1100, h}}, lbl::kParking);
  poly({{590, 175}, {650, 175}, {1100, h}, {150, h}}, lbl::kRoad);
  for (int k = 0; k < 9; ++k) {  // dashed centre line, wider and longer towards the camera
    const double t0 = k / 9.0, t1 = t0 + 0.06;
    const auto at = [&](double t, int side) {
      const double y = 175 + t * t * 200, half = 1 + 5 * t * t;
      return cv::Point(static_cast<int>(620 + side * half), static_cast<int>(y));
    };
    poly({at(t0, -1), at(t0, 1), at(t1, 1), at(t1, -1)}, lbl::kLaneMarking);
  }
  rect(0, 180, 420, 34, lbl::kFence);  // fence in front of the left buildings
  // Trees: trunks below crowns; a hedge of vegetation behind the fence.
  rect(0, 165, 480, 16, lbl::kVegetation);
  const int trees[][4] = {{150, 110, 70, 45},
                          {420, 130, 45, 32},
                          {900, 95, 80, 52},
                          {1160, 115, 60, 40},
                          {780, 145, 25, 18}};
  for (const auto& t : trees) {
    rect(t[0] - t[2] / 10, t[1], std::max(3, t[2] / 5), 250 - t[1], lbl::kTrunk);
    ellipse(t[0], t[1], t[2], t[3], lbl::kVegetation);
  }
  // Poles with signs.
  rect(300, 60, 5, 185, lbl::kPole);
  ellipse(302, 60, 14, 14, lbl::kTrafficSign);
  rect(1060, 40, 7, 240, lbl::kPole);
  rect(1040, 30, 46, 30, lbl::kTrafficSign);
  rect(705, 120, 3, 70, lbl::kPole);
  rect(700, 112, 12, 10, lbl::kTrafficSign);
  // Vehicles, far to near (nearer ones drawn last): {x, y, w, h, class}.
  const int vehicles[][5] = {
      {676, 178, 12, 7, lbl::kCar},           {690, 181, 24, 13, lbl::kCar},
      {560, 182, 36, 22, lbl::kCar},          {722, 190, 48, 26, lbl::kCar},
      {500, 170, 70, 62, lbl::kTruck},        {775, 205, 95, 50, lbl::kCar},
      {880, 235, 190, 95, lbl::kCar},         {1090, 280, 152, 95, lbl::kCar},
      {395, 178, 90, 44, lbl::kOtherVehicle}, {300, 240, 210, 105, lbl::kMovingCar}};
  uint16_t inst = 1;
  for (const auto& v : vehicles) {
    const uint16_t l = static_cast<uint16_t>(v[4]);
    rect(v[0], v[1] + v[3] / 3, v[2], v[3] - v[3] / 3, l, inst);                // body
    rect(v[0] + v[2] / 5, v[1], v[2] - 2 * (v[2] / 5), v[3] / 3 + 1, l, inst);  // cabin
    ++inst;
  }
  rect(770, 212, 18, 40, lbl::kBicyclist, inst++);    // a cyclist on the right lane
  rect(60, 250, 34, 20, lbl::kBicycle, inst++);       // a bicycle parked on the left sidewalk
  rect(1150, 225, 30, 24, lbl::kMotorcycle, inst++);  // a motorcycle on the right sidewalk
  // People on the sidewalks: {x, y, w, h}.
  const int people[][4] = {
      {120, 225, 14, 50}, {200, 205, 10, 32}, {1005, 200, 12, 40}, {612, 180, 4, 10}};
  for (const auto& p : people) {
    rect(p[0], p[1], p[2], p[3], lbl::kPerson, inst);
    ellipse(p[0] + p[2] / 2, p[1], p[2] / 2, p[2] / 2, lbl::kPerson);
    cv::ellipse(s.instances, cv::Point(p[0] + p[2] / 2, p[1]), cv::Size(p[2] / 2, p[2] / 2), 0, 0,
                360, cv::Scalar(inst), cv::FILLED);
    ++inst;
  }
  return s;
}

double pixelMiou(const cv::Mat& pred, const cv::Mat& gt) {
  unilips::eval::ConfusionMatrix cm;
  cm.addImages(pred, gt);
  return unilips::eval::computeIoU(cm).miou_pct;
}

// mIoU of the confusion matrix pooled over kSeeds runs, as a sequence of frames is evaluated.
double pooledMiou(const Scene& s, double strength) {
  SegmenterConfig cfg;
  cfg.strength = strength;
  unilips::eval::ConfusionMatrix cm;
  for (int seed = 0; seed < kSeeds; ++seed)
    cm.addImages(simulateSegmenter(s.labels, s.instances, cfg, seed), s.labels);
  return unilips::eval::computeIoU(cm).miou_pct;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

TEST(Segmenter, StrengthZeroIsThePerfectCopy) {
  const Scene s = makeStreet();
  SegmenterConfig cfg;
  cfg.strength = 0.0;
  cfg.strip_moving = false;
  EXPECT_TRUE(identical(simulateSegmenter(s.labels, s.instances, cfg, 7), s.labels));
  // Default: moving-* ids are output as their static class, nothing else changes.
  cfg.strip_moving = true;
  const cv::Mat pred = simulateSegmenter(s.labels, s.instances, cfg, 7);
  cv::Mat expected = s.labels.clone();
  expected.setTo(lbl::kCar, s.labels == lbl::kMovingCar);
  EXPECT_TRUE(identical(pred, expected));
  EXPECT_DOUBLE_EQ(pixelMiou(pred, s.labels), 100.0);
}

TEST(Segmenter, DefaultStrengthLandsInThePaperBand) {
  const Scene s = makeStreet();
  const double m = pooledMiou(s, 1.0);
  std::printf("pixel mIoU at strength 1 (pooled over %d seeds): %.2f %%\n", kSeeds, m);
  EXPECT_GE(m, kBand10Lo);
  EXPECT_LE(m, kBand10Hi);
}

TEST(Segmenter, MiouFallsMonotonicallyWithStrength) {
  const Scene s = makeStreet();
  const double strengths[] = {0.0, 0.5, 1.0, 1.5, 2.0};
  double m[5];
  for (int k = 0; k < 5; ++k) {
    m[k] = pooledMiou(s, strengths[k]);
    std::printf("strength %.1f: pixel mIoU %.2f %%\n", strengths[k], m[k]);
  }
  EXPECT_DOUBLE_EQ(m[0], 100.0);
  for (int k = 1; k < 5; ++k) EXPECT_LT(m[k], m[k - 1]) << "strength " << strengths[k];
  EXPECT_GE(m[1], kBand05Lo);
  EXPECT_LE(m[1], kBand05Hi);
  EXPECT_GE(m[3], kBand15Lo);
  EXPECT_LE(m[3], kBand15Hi);
  // Seed by seed as well: the errors at a higher strength contain those at a lower one.
  SegmenterConfig cfg;
  for (int seed = 0; seed < kSeeds; ++seed) {
    double prev = 101.0;
    for (double st : {0.0, 0.5, 1.0, 1.5}) {
      cfg.strength = st;
      const double mi = pixelMiou(simulateSegmenter(s.labels, s.instances, cfg, seed), s.labels);
      EXPECT_LT(mi, prev) << "seed " << seed << " strength " << st;
      prev = mi;
    }
  }
}

TEST(Segmenter, DeterministicPerSeed) {
  const Scene s = makeStreet();
  const SegmenterConfig cfg;
  const cv::Mat a = simulateSegmenter(s.labels, s.instances, cfg, 42);
  const cv::Mat b = simulateSegmenter(s.labels, s.instances, cfg, 42);
  const cv::Mat c = simulateSegmenter(s.labels, s.instances, cfg, 43);
  EXPECT_EQ(a.type(), CV_16UC1);
  EXPECT_TRUE(identical(a, b));
  EXPECT_FALSE(identical(a, c));
}

TEST(Segmenter, CarTruckConfusionsOccur) {
  const Scene s = makeStreet();
  const SegmenterConfig cfg;
  const cv::Mat gt_car = (s.labels == lbl::kCar) | (s.labels == lbl::kMovingCar);
  int car_as_truck = 0, truck_as_car = 0;
  for (int seed = 0; seed < 10; ++seed) {
    const cv::Mat pred = simulateSegmenter(s.labels, s.instances, cfg, seed);
    car_as_truck += cv::countNonZero(gt_car & (pred == lbl::kTruck));
    truck_as_car += cv::countNonZero((s.labels == lbl::kTruck) & (pred == lbl::kCar));
  }
  EXPECT_GT(car_as_truck, 0);
  EXPECT_GT(truck_as_car, 0);
}

TEST(Segmenter, ThinAndSmallThingsGetMissed) {
  const Scene s = makeStreet();
  SegmenterConfig cfg;  // only misses
  cfg.confusions.clear();
  cfg.bleed_px = cfg.jitter_px = cfg.blobs_per_image = 0.0;
  cfg.p_miss_thin = cfg.p_miss_small = 1.0;
  const cv::Mat pred = simulateSegmenter(s.labels, s.instances, cfg, 1);
  EXPECT_EQ(cv::countNonZero(pred == lbl::kPole), 0);
  EXPECT_EQ(cv::countNonZero(pred == lbl::kTrafficSign), 0);
  EXPECT_EQ(cv::countNonZero(pred == lbl::kTrunk), 0);
  // The far 12x7 car is absorbed by its surroundings, the near cars stay.
  EXPECT_NE(pred.at<uint16_t>(183, 681), lbl::kCar);
  EXPECT_EQ(pred.at<uint16_t>(300, 980), lbl::kCar);
}

TEST(Segmenter, ObjectsBleedOutward) {
  const Scene s = makeStreet();
  SegmenterConfig cfg;  // only bleeding
  cfg.confusions.clear();
  cfg.p_miss_thin = cfg.p_miss_small = cfg.jitter_px = cfg.blobs_per_image = 0.0;
  cfg.bleed_px = 3.0;
  const cv::Mat pred = simulateSegmenter(s.labels, s.instances, cfg, 3);
  const cv::Mat gt_car = (s.labels == lbl::kCar) | (s.labels == lbl::kMovingCar);
  EXPECT_EQ(cv::countNonZero(gt_car & (pred != lbl::kCar)), 0);  // objects only grow
  EXPECT_GT(cv::countNonZero(pred == lbl::kCar), cv::countNonZero(gt_car));
}

TEST(Segmenter, RejectsBadInput) {
  const Scene s = makeStreet();
  const SegmenterConfig cfg;
  cv::Mat wrong(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(simulateSegmenter(wrong, cv::Mat(), cfg, 0), std::invalid_argument);
  EXPECT_THROW(simulateSegmenter(s.labels, wrong, cfg, 0), std::invalid_argument);
  EXPECT_NO_THROW(simulateSegmenter(s.labels, cv::Mat(), cfg, 0));  // instances optional
}

}  // namespace
