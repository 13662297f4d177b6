// f_pose on simulated urban drives with exact ground truth: without the IMU and with it.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "unilips/eval/odometry.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

// Removes a folder when the test program ends.
struct Cleanup {
  fs::path dir;
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// A 40-frame urban drive with a turn (seed 2), simulated once for all tests of this binary and
// removed at exit (the cleanup is made after the path, so it is destroyed before it).
const fs::path& simulatedDrive() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("unilips_odo_" + std::to_string(::getpid()));
    sim::SimConfig c;
    c.frames = 40;
    c.camera = false;
    c.world.seed = 2;
    c.overwrite = true;
    sim::simulate(c, d);
    return d;
  }();
  static const Cleanup cleanup{dir};
  return dir;
}

eval::OdometryErrors runOn(bool use_imu) {
  const auto seq = io::openSequence(simulatedDrive());
  pipeline::LidarBranchConfig lidar;
  lidar.use_imu = use_imu;
  const auto est = pipeline::runOdometry(*seq, lidar);
  const auto gt = io::readKittiPoses(simulatedDrive() / "gt/poses.txt");
  eval::OdometryEvalConfig cfg;
  cfg.lengths_m = {10, 20};
  return eval::evaluateOdometry(est, gt, cfg);
}

}  // namespace

TEST(OdometrySim, UrbanWithoutAndWithImu) {
  const auto no_imu = runOn(false);
  const auto imu = runOn(true);
  std::printf(
      "sim urban 40 frames: no IMU t_rel %.3f %% ATE %.3f m | IMU t_rel %.3f %% ATE %.3f m\n",
      no_imu.t_rel_pct, no_imu.ate_m, imu.t_rel_pct, imu.ate_m);
  EXPECT_LE(no_imu.t_rel_pct, 1.0);
  EXPECT_LE(no_imu.ate_m, 0.5);
  EXPECT_LE(imu.t_rel_pct, 1.0);
  EXPECT_LE(imu.ate_m, 0.5);
}

// A highway log that starts at 26 m/s (2.6 m per sweep, before any velocity model exists) with
// the long-range LiDAR.
TEST(OdometrySim, HighwayStartingAtSpeed) {
  const fs::path dir = fs::temp_directory_path() / ("unilips_odo_hw_" + std::to_string(::getpid()));
  sim::SimConfig c;
  c.frames = 20;
  c.camera = false;
  c.lidar = "longrange";
  c.world.scene = sim::SceneKind::kHighway;
  c.world.seed = 1;
  c.overwrite = true;
  sim::simulate(c, dir);
  const auto seq = io::openSequence(dir);
  const auto est = pipeline::runOdometry(*seq, {});
  const auto gt = io::readKittiPoses(dir / "gt/poses.txt");
  eval::OdometryEvalConfig cfg;
  cfg.lengths_m = {10, 20};
  const auto e = eval::evaluateOdometry(est, gt, cfg);
  std::printf("sim highway 20 frames: t_rel %.3f %% ATE %.3f m, path %.1f m\n", e.t_rel_pct,
              e.ate_m, (gt.back().translation() - gt.front().translation()).norm());
  EXPECT_LE(e.t_rel_pct, 1.0);  // 2 m initial threshold: 100 % (the ego seemed to stand still)
  EXPECT_LE(e.ate_m, 0.3);
  fs::remove_all(dir);
}
