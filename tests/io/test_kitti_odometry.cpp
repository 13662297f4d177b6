// KittiOdometrySequence on the 3 real SemanticKITTI frames of sequence 00, and openSequence's
// format detection.
#include <gtest/gtest.h>

#include <set>

#include "io_test_util.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/io/kitti_odometry.hpp"
#include "unilips/io/sequence.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;

TEST(KittiOdometry, ThreeFramesWithOneKnownLabelPerPoint) {
  const KittiOdometrySequence seq(semanticKittiSeq());
  ASSERT_EQ(seq.numFrames(), 3u);
  EXPECT_EQ(seq.format(), "kitti_odometry");
  EXPECT_EQ(seq.frameName(2), "000002");
  std::set<uint16_t> classes;
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    const core::PointCloud cloud = seq.scan(i);
    EXPECT_GT(cloud.size(), 100000u);
    EXPECT_LT(cloud.size(), 130000u);
    EXPECT_FALSE(cloud.hasTime());  // odometry logs give no sweep times
    const auto labels = seq.labels(i);
    ASSERT_TRUE(labels.has_value());
    ASSERT_EQ(labels->size(), cloud.size());
    for (uint32_t w : *labels) {
      ASSERT_TRUE(core::isKnownLabel(core::semanticOf(w))) << "id " << core::semanticOf(w);
      classes.insert(core::semanticOf(w));
    }
  }
  EXPECT_TRUE(classes.count(core::label::kRoad));
  EXPECT_TRUE(classes.count(core::label::kCar));
  EXPECT_GE(classes.size(), 8u);
}

TEST(KittiOdometry, TimesCalibAndNoSensorExtras) {
  const KittiOdometrySequence seq(semanticKittiSeq());
  EXPECT_DOUBLE_EQ(seq.frameTime(0), 0.0);
  EXPECT_NEAR(seq.frameTime(1), 0.1037359, 1e-9);
  EXPECT_NEAR(seq.frameTime(2), 0.2073381, 1e-9);
  EXPECT_FALSE(seq.sweepTimes(0).has_value());
  EXPECT_TRUE(seq.imu().empty());
  EXPECT_TRUE(seq.cameras().empty());  // the sample has no image folders
  // Tr maps the LiDAR (x forward) to camera 0 (z forward): its rotation sends x to about z.
  const Eigen::Vector3d fwd = seq.T_cam0_lidar().rotation() * Eigen::Vector3d::UnitX();
  EXPECT_GT(fwd.z(), 0.999);
}

TEST(KittiOdometry, ReferencePosesAreInTheLidarFrame) {
  const KittiOdometrySequence seq(semanticKittiSeq());
  const auto poses = seq.referencePoses();
  ASSERT_TRUE(poses.has_value());
  ASSERT_EQ(poses->size(), 3u);
  EXPECT_TRUE(poses->front().isApprox(Eigen::Isometry3d::Identity(), 1e-6));
  // poses.txt: camera 0 moves 0.859 m (z, forward) per frame; in the LiDAR frame that is +x.
  for (std::size_t i = 1; i < 3; ++i) {
    const Eigen::Vector3d t = (*poses)[i].translation();
    EXPECT_NEAR(t.x(), 0.858 * double(i), 0.01 * double(i)) << i;
    EXPECT_LT(std::abs(t.y()), 0.1) << i;
    EXPECT_LT(std::abs(t.z()), 0.1) << i;
  }
}

TEST(OpenSequence, DetectsBothLayouts) {
  const auto raw = openSequence(rawDrive());
  EXPECT_EQ(raw->format(), "kitti_raw");
  EXPECT_EQ(raw->numFrames(), 40u);
  const auto odo = openSequence(semanticKittiSeq());
  EXPECT_EQ(odo->format(), "kitti_odometry");
  EXPECT_EQ(odo->numFrames(), 3u);
  const std::string msg = inputErrorOf([] { openSequence(dataDir()); });
  EXPECT_TRUE(contains(msg, dataDir().string())) << msg;
  EXPECT_TRUE(contains(msg, "not a KITTI raw drive")) << msg;
}

}  // namespace
}  // namespace unilips::io
