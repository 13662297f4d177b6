// f_pose on the real KITTI raw drive 0013 (40 frames) against the OXTS reference trajectory.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "unilips/eval/odometry.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/lidar_branch.hpp"

using namespace unilips;

namespace {
const std::filesystem::path kDrive =
    std::filesystem::path(UNILIPS_DATA_DIR) / "kitti_raw/2011_09_26/2011_09_26_drive_0013_sync";
}

TEST(OdometryKitti, Drive0013MatchesOxts) {
  const auto seq = io::openSequence(kDrive);
  pipeline::LidarBranchConfig cfg_no_imu;
  cfg_no_imu.use_imu = false;  // LiDAR only, as KISS-ICP
  const auto est = pipeline::runOdometry(*seq, cfg_no_imu);
  const auto ref = *seq->referencePoses();
  ASSERT_EQ(est.size(), ref.size());
  eval::OdometryEvalConfig cfg;
  cfg.lengths_m = {10};
  const auto e = eval::evaluateOdometry(est, ref, cfg);
  std::printf(
      "KITTI 0013 (40 frames, %.1f m): ATE %.3f m, t_rel(10 m) %.2f %%, final drift %.2f %%"
      " (KISS-ICP on this machine: 0.089 m, 2.88 %%, 2.5 %%)\n",
      e.path_length_m, e.ate_m, e.t_rel_pct, e.final_drift_pct);
  EXPECT_LE(e.ate_m, 0.15);
  EXPECT_LE(e.t_rel_pct, 3.0);
}
