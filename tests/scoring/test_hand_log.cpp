// evaluateFolder on the hand-made log (fixtures.hpp) with hand-made predictions: every figure is
// computed by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "fixtures.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/core/point_cloud.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/scoring/evaluate.hpp"

namespace unilips::scoring::test {
namespace {
namespace fs = std::filesystem;
using namespace core::label;

class HandLog : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gt_ = new fs::path(writeHandLog(freshDir("hand_gt"))); }
  static void TearDownTestSuite() {
    fs::remove_all(*gt_);
    delete gt_;
  }
  void SetUp() override { pred_ = freshDir("hand_pred"); }
  void TearDown() override { fs::remove_all(pred_); }

  static fs::path* gt_;
  fs::path pred_;
};
fs::path* HandLog::gt_ = nullptr;

const ProductReport& product(const EvalResult& r, const std::string& name) {
  for (const ProductReport& p : r.products)
    if (p.product == name) return p;
  throw std::runtime_error("no product " + name);
}

TEST_F(HandLog, TruthAsPredictionScoresPerfectly) {
  writeLabelFolder(pred_ / "labels", [](int, int k) { return uint32_t{handLabel(k)}; });
  const auto m = evaluateFolder(pred_, *gt_).metrics();
  EXPECT_DOUBLE_EQ(m.at("semantics.miou"), 100.0);
  // 18 labelled points per frame (unlabeled and outlier are ignored).
  EXPECT_EQ(m.at("semantics.points"), 18.0 * kFrames);
  // Four classes present: road, building, car (car and moving-car), vegetation.
  for (const char* c : {"road", "building", "car", "vegetation"})
    EXPECT_DOUBLE_EQ(m.at(std::string("semantics.iou.") + c), 100.0) << c;
  EXPECT_FALSE(m.count("semantics.iou.terrain"));  // absent from both: undefined, not listed
}

TEST_F(HandLog, BuildingPredictedAsVegetation) {
  writeLabelFolder(pred_ / "labels", [](int, int k) {
    const uint16_t l = handLabel(k);
    return uint32_t{l == kBuilding ? kVegetation : l};
  });
  const EvalResult r = evaluateFolder(pred_, *gt_);
  const auto m = r.metrics();
  // Per frame 4 building points predicted vegetation, 2 true vegetation points:
  // IoU_building = 0 / (0 + 0 + 4) = 0; IoU_vegetation = 2 / (2 + 4 FP + 0) = 1/3;
  // road and car 100; mIoU = (100 + 100 + 0 + 33.33) / 4 = 58.33 %.
  EXPECT_NEAR(m.at("semantics.iou.building"), 0.0, 1e-12);
  EXPECT_NEAR(m.at("semantics.iou.vegetation"), 100.0 / 3, 1e-9);
  EXPECT_NEAR(m.at("semantics.miou"), (200.0 + 100.0 / 3) / 4, 1e-9);
  EXPECT_TRUE(product(r, "semantics").scored);
  EXPECT_EQ(product(r, "semantics").frames, kFrames);
}

TEST_F(HandLog, MosWithFlippedPoints) {
  // 251 for the moving-car points (k 10, 11), 9 elsewhere; then frame 0 point 0 (road) flipped
  // to moving (1 FP), frame 0 point 18 (unlabeled truth: ignored) flipped to moving (no effect),
  // frame 1 point 10 flipped to static (1 FN). Moving truth: 2 x 32 = 64 points.
  // IoU = TP / (TP + FP + FN) = 63 / (63 + 1 + 1) = 96.923 %.
  writeLabelFolder(pred_ / "mos", [](int i, int k) {
    bool moving = k == 10 || k == 11;
    if ((i == 0 && (k == 0 || k == 18)) || (i == 1 && k == 10)) moving = !moving;
    return uint32_t{moving ? kMoving : kMosStatic};
  });
  const auto m = evaluateFolder(pred_, *gt_).metrics();
  EXPECT_NEAR(m.at("mos.iou"), 100.0 * 63 / 65, 1e-9);
}

TEST_F(HandLog, OdometryScaleErrorAndZigzag) {
  // Path: 31 m straight along x in 1 m steps, so the short lengths 10, 20, 50 m are scored.
  // Estimate 1 % too long: a segment of length L from frame i ends at the first j with
  // path(j) > path(i) + L, i.e. j = i + L + 1, and its error is 1 % of (L + 1) m:
  //   L = 10: 21 segments (i = 0..20), t_err = 0.01 * 11 / 10 = 1.1 %;
  //   L = 20: 11 segments (i = 0..10), t_err = 0.01 * 21 / 20 = 1.05 %; L = 50: none.
  //   Pooled: (21 * 1.1 + 11 * 1.05) / 32 = 1.0828125 %.
  std::vector<Eigen::Isometry3d> scaled;
  for (int i = 0; i < kFrames; ++i) scaled.push_back(handPose(i));
  for (auto& T : scaled) T.translation() *= 1.01;
  io::writeKittiPoses(pred_ / "poses" / "odometry.txt", scaled);
  // Zigzag: +d, -d, -d, +d repeated in z (d = 0.3 m). The offsets have zero mean and zero
  // correlation with the positions along the path, so no rigid motion reduces them and the ATE
  // after alignment is d.
  std::vector<Eigen::Isometry3d> zigzag;
  for (int i = 0; i < kFrames; ++i) {
    zigzag.push_back(handPose(i));
    zigzag.back().translation().z() = (i % 4 == 0 || i % 4 == 3) ? 0.3 : -0.3;
  }
  io::writeKittiPoses(pred_ / "poses" / "zigzag.txt", zigzag);

  const auto m = evaluateFolder(pred_, *gt_).metrics();  // default: poses/odometry.txt
  EXPECT_EQ(m.at("odometry.segments"), 32.0);
  EXPECT_NEAR(m.at("odometry.t_rel_pct"), 1.0828125, 1e-9);
  EXPECT_NEAR(m.at("odometry.r_rel_deg_per_m"), 0.0, 1e-6);
  EXPECT_NEAR(m.at("odometry.path_length_m"), 31.0, 1e-12);

  EvalOptions o;
  o.poses_file = "poses/zigzag.txt";
  const auto z = evaluateFolder(pred_, *gt_, o).metrics();
  EXPECT_NEAR(z.at("odometry.ate_m"), 0.3, 1e-9);
  EXPECT_NEAR(z.at("odometry.ate_rot_deg"), 0.0, 1e-9);

  // Standing still: every position at the origin aligns to the centroid of 0..31 m, so the ATE
  // is the RMS distance of the truth from it, sqrt((32^2 - 1) / 12) = 9.233 m.
  io::writeKittiPoses(pred_ / "poses" / "odometry.txt",
                      std::vector<Eigen::Isometry3d>(kFrames, Eigen::Isometry3d::Identity()));
  EXPECT_NEAR(evaluateFolder(pred_, *gt_).metrics().at("odometry.ate_m"),
              std::sqrt((32.0 * 32.0 - 1) / 12), 1e-9);
}

TEST_F(HandLog, MapScoresAndDensity) {
  io::writeKittiPoses(pred_ / "poses" / "refined.txt", [] {
    std::vector<Eigen::Isometry3d> p;
    for (int i = 0; i < kFrames; ++i) p.push_back(handPose(i));
    return p;
  }());
  // refined.ply: every static labelled point of every frame in the world; static.ply: every
  // point. Scored points (stride 10): k = 0 (road, static) and k = 10 (moving-car, dynamic) of
  // each frame; the nearest other point lies >= 0.7 m away (> 0.1 m).
  //   refined: SA = 100, DA = 100 (no map point near a moving one), AA = HA = 100.
  //   static: SA = 100, DA = 0, AA = HA = 0. No parked car point is scored: SA_parked = 100.
  std::vector<Eigen::Vector3f> statics, all;
  for (int i = 0; i < kFrames; ++i) {
    for (int k = 0; k < kPoints; ++k) {
      const Eigen::Vector3f p = handPose(i).cast<float>() * handPoint(k);
      all.push_back(p);
      if (!core::isMoving(handLabel(k))) statics.push_back(p);
    }
  }
  io::writePly(pred_ / "map" / "refined.ply", statics);
  io::writePly(pred_ / "map" / "static.ply", all);
  // Dense scans: the raw scan twice -> density ratio 2 (every point within 0-80 m: the farthest
  // lies at |(24, 13.3, 0)| = 27.4 m).
  core::PointCloud twice;
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < kPoints; ++k) twice.xyz.push_back(handPoint(k));
  for (int i = 0; i < kFrames; ++i)
    io::writeKittiBin(pred_ / "dense" / "velodyne" / (frameName(i) + ".bin"), twice);

  const auto m = evaluateFolder(pred_, *gt_).metrics();
  EXPECT_DOUBLE_EQ(m.at("map.sa"), 100.0);
  EXPECT_DOUBLE_EQ(m.at("map.da"), 100.0);
  EXPECT_DOUBLE_EQ(m.at("map.aa"), 100.0);
  EXPECT_DOUBLE_EQ(m.at("map.sa_parked"), 100.0);
  EXPECT_DOUBLE_EQ(m.at("map_init.sa"), 100.0);
  EXPECT_DOUBLE_EQ(m.at("map_init.da"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("map_init.aa"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("depth.density_ratio"), 2.0);
  EXPECT_DOUBLE_EQ(m.at("depth.density_ratio_0_80"), 2.0);
  EXPECT_TRUE(std::isnan(m.at("depth.density_ratio_80_150")));  // no raw point there
}

TEST_F(HandLog, ProductWithoutTruthIsSkippedWithTheReason) {
  writeLabelFolder(pred_ / "labels", [](int, int k) { return uint32_t{handLabel(k)}; });
  fs::create_directories(pred_ / "boxes");
  std::ofstream(pred_ / "boxes" / "000000.txt") << "# no boxes\n";
  const EvalResult r = evaluateFolder(pred_, *gt_);
  const ProductReport& b = product(r, "boxes");
  EXPECT_FALSE(b.scored);
  EXPECT_NE(b.note.find("no boxes"), std::string::npos) << b.note;
  EXPECT_FALSE(r.boxes.has_value());
  EXPECT_TRUE(r.semantics.has_value());
  EXPECT_NE(formatTable(r).find("skipped"), std::string::npos);
}

}  // namespace
}  // namespace unilips::scoring::test
