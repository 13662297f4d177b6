// `unilips run` end to end on a simulated drive (exact ground truth) and on the real KITTI raw
// frames: outputs written in the documented layout, metrics against the ground truth.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "unilips/io/label_file.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/run.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

fs::path tempPath(const std::string& name) {
  return fs::temp_directory_path() / ("unilips_run_" + name + "_" + std::to_string(::getpid()));
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(Run, SimulatedDriveWritesPosesMovingFlagsAndMetrics) {
  const fs::path drive = tempPath("sim"), out = tempPath("out");
  sim::SimConfig c;
  c.frames = 25;
  c.camera = false;
  c.world.seed = 2;
  c.world.traffic_density = 2;  // enough movers to score f_mos
  sim::simulate(c, drive);
  pipeline::runPipeline(drive, out, {});
  const auto seq = io::openSequence(drive);
  ASSERT_EQ(io::readKittiPoses(out / "poses/odometry.txt").size(), 25u);
  const auto flags = io::readLabels(out / "mos_init/0000000012.label", seq->scan(12).size());
  for (uint32_t w : flags) ASSERT_TRUE(w == 9 || w == 251) << w;
  const auto m = readJson(out / "metrics.json");
  for (const char* key :
       {"odometry.t_rel_pct", "odometry.ate_m", "mos_init.iou", "map.sa", "map.da", "mapping.ate_m",
        "runtime.odometry_s", "runtime.mos_init_s", "runtime.mapping_s"})
    ASSERT_TRUE(m.contains(key)) << key;
  EXPECT_EQ(io::readKittiPoses(out / "poses/refined.txt").size(), 25u);
  EXPECT_LE(m["mapping.ate_m"].get<double>(), 0.5);
  EXPECT_GE(m["map.sa"].get<double>(), 95.0);  // parked cars and the background stay in M
  EXPECT_GE(m["map.da"].get<double>(), 90.0);  // movers leave it
  EXPECT_GE(m["map.sa_parked"].get<double>(), 98.0);
  EXPECT_GT(fs::file_size(out / "map/static.ply"), 1000u);
  EXPECT_LE(m["odometry.t_rel_pct"].get<double>(), 1.0);
  EXPECT_LE(m["odometry.ate_m"].get<double>(), 0.5);
  EXPECT_GE(m["mos_init.iou"].get<double>(), 50.0);
  EXPECT_TRUE(fs::exists(out / "run.yaml"));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  // A second run finds every stage up to date and keeps the folder as it is.
  const auto again = pipeline::runPipeline(drive, out, {});
  EXPECT_TRUE(again.stages_run.empty());
  EXPECT_EQ(again.stages_skipped.size(), 6u);
  EXPECT_EQ(io::readKittiPoses(out / "poses/odometry.txt").size(), 25u);
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  fs::remove_all(drive);
  fs::remove_all(out);
}

TEST(Run, RealKittiRawDrive) {
  const fs::path drive =
      fs::path(UNILIPS_DATA_DIR) / "kitti_raw/2011_09_26/2011_09_26_drive_0013_sync";
  const fs::path out = tempPath("kitti");
  pipeline::runPipeline(drive, out, {});
  const auto m = readJson(out / "metrics.json");
  EXPECT_LE(m["odometry.ate_m"].get<double>(), 0.15);
  EXPECT_FALSE(m.contains("mos_init.iou"));  // KITTI raw has no labels
  fs::remove_all(out);
}

TEST(Run, BadInputNamesTheFolder) {
  const fs::path missing = tempPath("missing");
  try {
    pipeline::runPipeline(missing, tempPath("never"), {});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tempPath("never")));
}

// Odd input: an empty scan in the middle of the log is skipped with a warning, not a crash; its
// pose is predicted and its moving-flag file is empty.
TEST(Run, EmptyFrameIsSkipped) {
  const fs::path drive = tempPath("empty"), out = tempPath("empty_out");
  sim::SimConfig c;
  c.frames = 12;
  c.camera = false;
  c.world.seed = 4;
  sim::simulate(c, drive);
  { std::ofstream(drive / "velodyne_points/data/0000000006.bin", std::ios::trunc); }
  // Its label file stays: scoring must not trip over it either.
  pipeline::runPipeline(drive, out.string() + "/", {});  // a trailing slash is fine too
  const auto poses = io::readKittiPoses(out / "poses/odometry.txt");
  const auto gt = io::readKittiPoses(drive / "gt/poses.txt");
  ASSERT_EQ(poses.size(), 12u);
  EXPECT_LT((poses[6].translation() - gt[6].translation()).norm(), 0.2);  // predicted
  EXPECT_LT((poses[11].translation() - gt[11].translation()).norm(), 0.2);
  EXPECT_EQ(fs::file_size(out / "mos_init/0000000006.label"), 0u);
  EXPECT_EQ(fs::file_size(out / "mos/0000000006.label"), 0u);  // the fusion stage skips it too
  fs::remove_all(drive);
  fs::remove_all(out);
}

// Odd input: frames missing from the log (a jump of 0.3 s) are bridged by the constant-velocity
// prediction scaled to the gap; the run goes on and the trajectory stays on track.
TEST(Run, JumpInTheLogIsBridged) {
  const fs::path drive = tempPath("jump"), out = tempPath("jump_out");
  sim::SimConfig c;
  c.frames = 20;
  c.camera = false;
  c.world.seed = 6;
  sim::simulate(c, drive);
  for (const char* name : {"0000000008", "0000000009", "0000000010"}) {
    fs::remove(drive / "velodyne_points/data" / (std::string(name) + ".bin"));
    fs::remove(drive / "gt/labels" / (std::string(name) + ".label"));
  }
  for (const char* file : {"timestamps.txt", "timestamps_start.txt", "timestamps_end.txt"}) {
    const fs::path p = drive / "velodyne_points" / file;
    std::ifstream in(p);
    std::string line, kept;
    for (int i = 0; std::getline(in, line); ++i)
      if (i < 8 || i > 10) kept += line + "\n";
    in.close();
    std::ofstream(p) << kept;
  }
  pipeline::runPipeline(drive, out, {});
  const auto m = readJson(out / "metrics.json");
  EXPECT_EQ(io::readKittiPoses(out / "poses/odometry.txt").size(), 17u);
  std::printf("jump of 0.4 s bridged: ATE %.3f m\n", m["odometry.ate_m"].get<double>());
  EXPECT_LE(m["odometry.ate_m"].get<double>(), 0.2);
  fs::remove_all(drive);
  fs::remove_all(out);
}
