// The boxes and dense-depth stages of `unilips run` on a short simulated drive (exact ground
// truth): boxes scored against the moving ground-truth boxes, the per-frame and nuScenes-style
// files agree, dense depth maps beat accumulation without culling, density is several times the
// raw scan's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "unilips/io/boxes_file.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/run.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class OutputStages : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = fs::temp_directory_path() / ("unilips_outputs_" + std::to_string(::getpid()));
    sim::SimConfig c;
    c.frames = 30;
    c.world.seed = 2;
    c.world.traffic_density = 2;  // enough movers to score
    c.overwrite = true;
    sim::simulate(c, base_ / "drive");
    pipeline::runPipeline(base_ / "drive", base_ / "out", {});
    pipeline::RunConfig none;
    none.boxes.enabled = false;
    none.densify.write_scans = false;
    none.densify.frame.culling.rule = densify::CullingRule::none;
    none.densify.cull_per_camera = false;
    none.densify.depth_window_half_px = 0;
    none.densify.depth_edge_half_px = 0;
    none.densify.frame.seen_through.enabled = false;
    none.densify.compensate_ego_motion = false;  // depth maps as of the scan's time
    pipeline::runPipeline(base_ / "drive", base_ / "none", none);
  }
  static void TearDownTestSuite() { fs::remove_all(base_); }
  static fs::path base_;
};
fs::path OutputStages::base_;

}  // namespace

TEST_F(OutputStages, BoxesAreScoredAgainstTheMovingTruth) {
  const auto m = readJson(base_ / "out/metrics.json");
  for (const char* key : {"boxes.map", "boxes.nds", "boxes.ate_m", "boxes.aoe_rad",
                          "boxes.map_unsmoothed", "boxes.map_6m", "runtime.boxes_s"})
    ASSERT_TRUE(m.contains(key)) << key;
  std::printf("boxes mAP %.2f NDS %.2f ATE %.3f AOE %.3f (tracker alone: mAP %.2f NDS %.2f)\n",
              m["boxes.map"].get<double>(), m["boxes.nds"].get<double>(),
              m["boxes.ate_m"].get<double>(), m["boxes.aoe_rad"].get<double>(),
              m["boxes.map_unsmoothed"].get<double>(), m["boxes.nds_unsmoothed"].get<double>());
  EXPECT_GE(m["boxes.map"].get<double>(), 40.0);
  EXPECT_GE(m["boxes.nds"].get<double>(), 35.0);
  EXPECT_LE(m["boxes.ate_m"].get<double>(), 0.6);
  EXPECT_FALSE(readJson(base_ / "none/metrics.json").contains("boxes.map"));  // disabled
}

TEST_F(OutputStages, PerFrameBoxesAndTheLogJsonAgree) {
  const auto seq = io::openSequence(base_ / "drive");
  const auto poses = io::readKittiPoses(base_ / "out/poses/refined.txt");
  const auto world = io::readNuscenesJson(base_ / "out/boxes/boxes.json");
  ASSERT_EQ(world.size(), seq->numFrames());
  std::size_t total = 0;
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    const auto lidar = io::readFrameBoxes(base_ / "out/boxes" / (seq->frameName(i) + ".txt"));
    const auto& w = world.at(seq->frameName(i));
    ASSERT_EQ(lidar.size(), w.size()) << i;
    total += lidar.size();
    for (std::size_t k = 0; k < lidar.size(); ++k) {
      EXPECT_TRUE(lidar[k].moving);
      EXPECT_GE(lidar[k].track_id, 1);
      EXPECT_EQ(lidar[k].track_id, w[k].track_id);
      EXPECT_LT((poses[i] * lidar[k].centre - w[k].centre).norm(), 1e-3) << i << " " << k;
    }
  }
  EXPECT_GT(total, 20u);
}

TEST_F(OutputStages, CullingMakesDenseDepthBetterThanPlainAccumulation) {
  const auto m = readJson(base_ / "out/metrics.json");
  const auto n = readJson(base_ / "none/metrics.json");
  for (const char* key : {"depth.mae_0_80", "depth.rmse_0_80", "depth.density_ratio",
                          "depth.density_ratio_0_80", "depth.raw_mae_0_80", "runtime.densify_s"})
    ASSERT_TRUE(m.contains(key)) << key;
  std::printf("depth MAE 0-80 m: culled %.3f, no culling %.3f, raw %.3f; density %.2f x\n",
              m["depth.mae_0_80"].get<double>(), n["depth.mae_0_80"].get<double>(),
              m["depth.raw_mae_0_80"].get<double>(), m["depth.density_ratio_0_80"].get<double>());
  EXPECT_LT(m["depth.mae_0_80"].get<double>(), 0.8 * n["depth.mae_0_80"].get<double>());
  EXPECT_LT(m["depth.rmse_0_80"].get<double>(), n["depth.rmse_0_80"].get<double>());
  EXPECT_GE(m["depth.density_ratio_0_80"].get<double>(), 2.0);
  EXPECT_GT(m["depth.coverage_pct_0_80"].get<double>(),
            2 * m["depth.raw_coverage_pct_0_80"].get<double>());
}

// The defaults against the raw scan's own depth maps, bin by bin where both have pixels; and
// the raw maps moved to the exposure time (the simulated camera fires 10 ms after the scan)
// are nearer the truth than those as of the scan's time.
TEST_F(OutputStages, DenseDepthBeatsTheRawScanInEveryBin) {
  const auto m = readJson(base_ / "out/metrics.json");
  const auto n = readJson(base_ / "none/metrics.json");
  int bins = 0;
  for (const char* bin : {"0_80", "80_150", "150_250"}) {
    const std::string dense = std::string("depth.mae_") + bin,
                      raw = "depth.raw_mae_" + std::string(bin);
    if (!m.contains(dense) || !m[dense].is_number() || !m[raw].is_number()) continue;
    ++bins;
    std::printf("depth MAE %s m: dense %.3f, raw %.3f\n", bin, m[dense].get<double>(),
                m[raw].get<double>());
    EXPECT_LT(m[dense].get<double>(), m[raw].get<double>()) << bin;
  }
  EXPECT_GE(bins, 1);
  std::printf("raw MAE 0-80 m at the exposure time %.3f, at the scan's time %.3f\n",
              m["depth.raw_mae_0_80"].get<double>(), n["depth.raw_mae_0_80"].get<double>());
  EXPECT_LT(m["depth.raw_mae_0_80"].get<double>(), 0.95 * n["depth.raw_mae_0_80"].get<double>());
}

TEST_F(OutputStages, DenseFilesHoldTheRawScanAndMore) {
  const auto seq = io::openSequence(base_ / "drive");
  const std::string name = seq->frameName(15);
  const core::PointCloud dense = io::readKittiBin(base_ / "out/dense/velodyne" / (name + ".bin"));
  EXPECT_GE(dense.size(), 2 * seq->scan(15).size());
  const cv::Mat depth = io::readDepthPng(base_ / "out/dense/depth_image_02" / (name + ".png"));
  EXPECT_EQ(depth.cols, seq->cameras()[0].width);
  EXPECT_EQ(depth.rows, seq->cameras()[0].height);
  EXPECT_GT(cv::countNonZero(depth), depth.total() / 20);
  EXPECT_FALSE(fs::exists(base_ / "none/dense/velodyne"));  // write_scans: false
}

// Highway traffic at 25-35 m/s with the long-range LiDAR: boxes are scored, and moving the
// detections from the beam's capture time to the frame time is what keeps ATE low.
TEST(OutputStagesHighway, DetectionsMovedToTheFrameTime) {
  const fs::path base =
      fs::temp_directory_path() / ("unilips_outputs_hw_" + std::to_string(::getpid()));
  sim::SimConfig c;
  c.frames = 24;
  c.camera = false;
  c.lidar = "longrange";
  c.world.scene = sim::SceneKind::kHighway;
  c.overwrite = true;
  sim::simulate(c, base / "drive");
  pipeline::RunConfig config;
  config.densify.enabled = false;
  pipeline::runPipeline(base / "drive", base / "on", config);
  config.boxes.capture_time = false;
  pipeline::runPipeline(base / "drive", base / "off", config);
  const auto on = readJson(base / "on/metrics.json"), off = readJson(base / "off/metrics.json");
  std::printf("highway boxes: mAP %.2f ATE %.3f (at capture time: mAP %.2f ATE %.3f)\n",
              on["boxes.map"].get<double>(), on["boxes.ate_m"].get<double>(),
              off["boxes.map"].get<double>(), off["boxes.ate_m"].get<double>());
  EXPECT_LT(on["boxes.ate_m"].get<double>(), 0.8 * off["boxes.ate_m"].get<double>());
  EXPECT_GT(on["boxes.map"].get<double>(), off["boxes.map"].get<double>());
  EXPECT_LE(on["odometry.t_rel_pct"].get<double>(), 1.0);
  fs::remove_all(base);
}
