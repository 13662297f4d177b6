// simulate() writes a KITTI-raw-like drive that the KITTI raw reader opens, byte-identical for
// a seed and different for another.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "unilips/io/image_png.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("unilips_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

sim::SimConfig small(uint64_t seed) {
  sim::SimConfig c;
  c.frames = 3;
  c.world.seed = seed;
  c.world.traffic_density = 0.5;
  return c;
}

}  // namespace

TEST(SimulateFiles, SameSeedSameBytesOtherSeedOtherBytes) {
  const fs::path a = tempDir("a"), b = tempDir("b"), c = tempDir("c");
  sim::simulate(small(7), a);
  sim::simulate(small(7), b);
  sim::simulate(small(8), c);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(slurp(e.path()), slurp(b / rel)) << rel;
    ++files;
  }
  EXPECT_GE(files, 60);  // 3 frames x (scan, labels, boxes, 5 images) + 31 oxts + calib, yaml
  const fs::path scan = "velodyne_points/data/0000000001.bin";
  EXPECT_NE(slurp(a / scan), slurp(c / scan));
  EXPECT_FALSE(fs::exists(a.string() + ".partial"));
  // The folder exists now: a second run without overwrite refuses and leaves it untouched.
  EXPECT_THROW(sim::simulate(small(9), a), std::runtime_error);
  EXPECT_EQ(slurp(a / scan), slurp(b / scan));
  for (const auto& p : {a, b, c}) fs::remove_all(p);
}

TEST(SimulateFiles, KittiRawReaderReadsTheSimulatorsOutput) {
  const fs::path dir = tempDir("read");
  sim::SimConfig cfg = small(3);
  cfg.frames = 6;
  const sim::SimSummary summary = sim::simulate(cfg, dir);
  const auto seq = io::openSequence(dir);
  EXPECT_EQ(seq->format(), "kitti_raw");
  ASSERT_EQ(seq->numFrames(), 6u);
  ASSERT_EQ(seq->cameras().size(), 1u);
  EXPECT_EQ(seq->cameras()[0].width, 1242);
  EXPECT_EQ(seq->image(0, 2).rows, 375);
  EXPECT_NEAR(seq->imu().size(), 61, 1);  // 100 Hz over 0.6 s
  const auto scan = seq->scan(2);
  EXPECT_NEAR(static_cast<double>(scan.size()), summary.mean_points_per_scan,
              0.1 * summary.mean_points_per_scan);
  ASSERT_TRUE(scan.hasTime());
  const auto labels = seq->labels(2);
  ASSERT_TRUE(labels);
  EXPECT_EQ(labels->size(), scan.size());
  // The reference trajectory from the OXTS files (Mercator, through T_velo_imu) equals the
  // ground-truth LiDAR poses.
  const auto ref = seq->referencePoses();
  ASSERT_TRUE(ref);
  const auto gt = io::readKittiPoses(dir / "gt/poses.txt");
  ASSERT_EQ(gt.size(), ref->size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_LT(((*ref)[i].translation() - gt[i].translation()).norm(), 1e-3) << i;
    EXPECT_LT(((*ref)[i].rotation() - gt[i].rotation()).norm(), 1e-6) << i;
  }
  const cv::Mat depth = io::readDepthPng(dir / "gt/depth_image_02/0000000002.png");
  EXPECT_GT(cv::countNonZero(depth > 0), 0.5 * depth.total());
  fs::remove_all(dir);
}
