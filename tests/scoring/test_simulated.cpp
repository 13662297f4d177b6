// Boxes and depth on a copy of the 3-frame simulated drive (KITTI-raw-like, with gt/boxes and
// gt/depth_image_02): the ground-truth boxes are replaced by hand-made ones, predictions are
// derived from the truth with known changes, and the figures are computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/io/boxes_file.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/scoring/evaluate.hpp"

namespace unilips::scoring::test {
namespace {
namespace fs = std::filesystem;

core::Box3 car(double x, double y, bool moving, int track) {
  core::Box3 b;
  b.centre = {x, y, -0.8};
  b.size_lwh = {4.2, 1.8, 1.5};
  b.yaw = 0.3;
  b.label = core::label::kCar;
  b.track_id = track;
  b.num_points = 40;
  b.moving = moving;
  b.score = 0.9;
  return b;
}

// Per frame f: moving cars at (10 + f, 3) and (-20, -5 - f), a moving car at 70 m (beyond the
// 50 m car range: dropped from truth and prediction alike), a parked car at (15, -8).
std::vector<core::Box3> handBoxes(int f) {
  return {car(10 + f, 3, true, 1), car(-20, -5 - f, true, 2), car(70, 0, true, 3),
          car(15, -8, false, 4)};
}

class Simulated : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    gt_ = new fs::path(freshDir("sim_gt") / "drive");
    fs::copy(simulatedDrive(), *gt_, fs::copy_options::recursive);
    seq_ = io::openSequence(*gt_).release();
    for (int f = 0; f < kSimFrames; ++f)
      io::writeFrameBoxes(*gt_ / "gt" / "boxes" / (seq_->frameName(f) + ".txt"), handBoxes(f));
  }
  static void TearDownTestSuite() {
    delete seq_;
    fs::remove_all(gt_->parent_path());
    delete gt_;
  }
  void SetUp() override { pred_ = freshDir("sim_pred"); }
  void TearDown() override { fs::remove_all(pred_); }

  // Writes boxes/<frame>.txt: the hand-made boxes of each frame that keep(f, index) accepts.
  template <class Keep>
  void writeBoxes(Keep keep) {
    for (int f = 0; f < kSimFrames; ++f) {
      std::vector<core::Box3> boxes;
      const auto all = handBoxes(f);
      for (std::size_t j = 0; j < all.size(); ++j)
        if (keep(f, j)) boxes.push_back(all[j]);
      io::writeFrameBoxes(pred_ / "boxes" / (seq_->frameName(f) + ".txt"), boxes);
    }
  }

  static fs::path* gt_;
  static io::Sequence* seq_;
  fs::path pred_;
};
fs::path* Simulated::gt_ = nullptr;
io::Sequence* Simulated::seq_ = nullptr;

// AP of one class whose predictions are all right (precision 1) up to recall r_max: the recall
// bins 0.11 .. 1.00 (90 of them) with recall <= r_max count 1, the rest 0, in %.
double apUpTo(double r_max) {
  int bins = 0;
  for (int k = 11; k <= 100; ++k) bins += k / 100.0 <= r_max + 1e-12;
  return 100.0 * bins / 90;
}

TEST_F(Simulated, BoxesPerfectDroppedAndAll) {
  writeBoxes([](int, std::size_t j) { return j < 3; });  // the moving boxes
  auto m = evaluateFolder(pred_, *gt_).metrics();
  // 6 scored truths (2 per frame), all matched exactly: AP 100 at every threshold, TP errors 0,
  // AAE 1 (attributes off): NDS = (5 * 1 + 4 * (1 - 0) + (1 - 1)) / 10 = 90 %.
  EXPECT_DOUBLE_EQ(m.at("boxes.gt.car"), 6.0);
  EXPECT_NEAR(m.at("boxes.map"), 100.0, 1e-9);
  EXPECT_NEAR(m.at("boxes.nds"), 90.0, 1e-9);
  EXPECT_NEAR(m.at("boxes.ate_m"), 0.0, 1e-9);
  EXPECT_NEAR(m.at("boxes.map_6m"), 100.0, 1e-9);

  // --boxes-all: the parked car is scored too (9 truths), recall at most 6 / 9: AP = 56 / 90.
  EvalOptions all;
  all.boxes_all = true;
  EXPECT_NEAR(evaluateFolder(pred_, *gt_, all).metrics().at("boxes.map"), apUpTo(6.0 / 9), 1e-9);
  EXPECT_NEAR(apUpTo(6.0 / 9), 100.0 * 56 / 90, 1e-9);

  // One moving box dropped (frame 2, the first car): recall at most 5 / 6, AP = 73 / 90.
  writeBoxes([](int f, std::size_t j) { return j < 3 && !(f == 2 && j == 0); });
  m = evaluateFolder(pred_, *gt_).metrics();
  EXPECT_NEAR(m.at("boxes.map"), 100.0 * 73 / 90, 1e-9);
  EXPECT_NEAR(m.at("boxes.ap.car"), 100.0 * 73 / 90, 1e-9);
}

TEST_F(Simulated, BoxesFromNuscenesJsonInTheWorldFrame) {
  // boxes.json holds world-frame boxes (the frame of poses/refined.txt, here the truth's poses);
  // moved back into each LiDAR frame they are the truth: mAP 100.
  const auto poses = *seq_->referencePoses();
  io::writeKittiPoses(pred_ / "poses" / "refined.txt", poses);
  std::vector<std::string> names;
  std::vector<std::vector<core::Box3>> world;
  for (int f = 0; f < kSimFrames; ++f) {
    names.push_back(seq_->frameName(f));
    world.emplace_back();
    for (core::Box3 b : handBoxes(f)) {
      if (!b.moving) continue;
      const Eigen::Vector3d h =
          poses[f].linear() * Eigen::Vector3d(std::cos(b.yaw), std::sin(b.yaw), 0);
      b.centre = poses[f] * b.centre;
      b.yaw = std::atan2(h.y(), h.x());
      world.back().push_back(b);
    }
  }
  io::writeNuscenesJson(pred_ / "boxes" / "boxes.json", names, world, "test");
  const EvalResult r = evaluateFolder(pred_, *gt_);
  EXPECT_NEAR(r.metrics().at("boxes.map"), 100.0, 1e-6);
  EXPECT_NEAR(r.metrics().at("boxes.ate_m"), 0.0, 1e-6);
}

TEST_F(Simulated, DepthPlusKnownOffsets) {
  // Prediction = truth + 1 m on frames 0 and 1, + 3 m on frame 2, wherever the truth has depth.
  // Per bin, MAE and RMSE per image are the offset exactly (depths are multiples of 1/256 m, so
  // the PNG stores them exactly), and the mean over the images with pixels in the bin is the
  // mean of their offsets (5/3 m when all three have pixels there); coverage 100 %.
  const std::vector<double> edges = {0, 80, 150, 250};
  std::vector<double> offset_sum(3, 0.0);
  std::vector<int> images(3, 0);
  for (int f = 0; f < kSimFrames; ++f) {
    const cv::Mat gt = *seq_->depth(0, f);
    const float offset = f == 2 ? 3.0f : 1.0f;
    cv::Mat pred = gt + offset;
    pred.setTo(0, gt <= 0);
    io::writeDepthPng(pred_ / "dense" / "depth_image_02" / (seq_->frameName(f) + ".png"), pred);
    for (int b = 0; b < 3; ++b) {
      const cv::Mat in_bin = (gt >= edges[b]) & (gt < edges[b + 1]) & (gt > 0);
      if (cv::countNonZero(in_bin) == 0) continue;
      offset_sum[b] += offset;
      ++images[b];
    }
  }
  ASSERT_EQ(images[0], 3);
  const auto m = evaluateFolder(pred_, *gt_).metrics();
  EXPECT_NEAR(m.at("depth.mae_0_80"), 5.0 / 3, 1e-5);
  EXPECT_NEAR(m.at("depth.rmse_0_80"), 5.0 / 3, 1e-5);
  EXPECT_NEAR(m.at("depth.coverage_pct_0_80"), 100.0, 1e-9);
  EXPECT_GT(m.at("depth.pixels_0_80"), 1000.0);
  for (int b = 1; b < 3; ++b) {
    const std::string k =
        "depth.mae_" + std::to_string(int(edges[b])) + "_" + std::to_string(int(edges[b + 1]));
    if (images[b] == 0)
      EXPECT_TRUE(std::isnan(m.at(k))) << k;
    else
      EXPECT_NEAR(m.at(k), offset_sum[b] / images[b], 1e-5) << k;
  }

  // A PNG of another size names the file and both sizes; a missing frame names the frame.
  const fs::path bad = pred_ / "dense" / "depth_image_02" / (seq_->frameName(1) + ".png");
  io::writeDepthPng(bad, cv::Mat(10, 20, CV_32FC1, cv::Scalar(5.0f)));
  try {
    evaluateFolder(pred_, *gt_);
    ADD_FAILURE() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("20x10"), std::string::npos) << e.what();
  }
  fs::remove(bad);
  try {
    evaluateFolder(pred_, *gt_);
    ADD_FAILURE() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(seq_->frameName(1)), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace unilips::scoring::test
