// f_pose on the real KITTI raw drive 0013 (40 frames) against the OXTS reference trajectory.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "odometry_runner.hpp"

using namespace unilips;

namespace {
const std::filesystem::path kDrive = std::filesystem::path(UNILIPS_DATA_DIR) /
                                     "kitti_raw/2011_09_26/2011_09_26_drive_0013_sync";
}

TEST(OdometryKitti, Drive0013MatchesOxts) {
  const auto seq = io::openSequence(kDrive);
  odometry::Odometry odo;
  const auto est = odometry::testing::runOdometry(*seq, odo);
  const auto ref = *seq->referencePoses();
  ASSERT_EQ(est.size(), ref.size());
  double err_end = (est.back().translation() - ref.back().translation()).norm();
  double path = 0;
  for (std::size_t i = 1; i < ref.size(); ++i) path += (ref[i].translation() - ref[i - 1].translation()).norm();
  std::printf("end error %.3f m over %.1f m (%.2f %%)\n", err_end, path, 100 * err_end / path);
  EXPECT_LT(err_end / path, 0.03);
}
