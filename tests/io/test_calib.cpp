// KITTI calibration files and the cameras built from them.
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "unilips/io/kitti_calib.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;

TEST(Calib, ParsesNumbersAndKeepsText) {
  const CalibFile c = readCalibFile(rawDateDir() / "calib_cam_to_cam.txt");
  EXPECT_EQ(c.text.at("calib_time"), " 09-Jan-2012 13:57:47");
  EXPECT_FALSE(c.has("calib_time"));
  EXPECT_TRUE(c.has("P_rect_02"));
  EXPECT_DOUBLE_EQ(c.get("corner_dist", 1)[0], 0.0995);
  const std::vector<double> s = c.get("S_rect_02", 2);
  EXPECT_EQ(s[0], 1242.0);
  EXPECT_EQ(s[1], 375.0);
  const std::string msg = inputErrorOf([&] { c.get("P_rect_02", 9); });
  EXPECT_TRUE(contains(msg, "calib_cam_to_cam.txt: key P_rect_02 has 12 values, expected 9"))
      << msg;
}

TEST(Calib, KittiRawCameraComposesRectification) {
  const CalibFile c2c = readCalibFile(rawDateDir() / "calib_cam_to_cam.txt");
  const CalibFile v2c = readCalibFile(rawDateDir() / "calib_velo_to_cam.txt");
  const core::Camera cam = kittiRawCamera(c2c, v2c, 2);
  EXPECT_EQ(cam.name, "image_02");
  EXPECT_EQ(cam.width, 1242);
  EXPECT_EQ(cam.height, 375);
  EXPECT_DOUBLE_EQ(cam.P(0, 0), 721.5377);
  EXPECT_DOUBLE_EQ(cam.P(0, 3), 44.85728);
  // T_cam_lidar = R_rect_00 * [R|T]: check entries by hand (the builder projects the 7-digit
  // rotations onto SO(3), which moves entries by < 1e-6).
  const std::vector<double> rr = c2c.get("R_rect_00", 9), R = v2c.get("R", 9), T = v2c.get("T", 3);
  const double t0 = rr[0] * T[0] + rr[1] * T[1] + rr[2] * T[2];
  EXPECT_NEAR(cam.T_cam_lidar.translation().x(), t0, 1e-6);
  const double r01 = rr[0] * R[1] + rr[1] * R[4] + rr[2] * R[7];
  EXPECT_NEAR(cam.T_cam_lidar.linear()(0, 1), r01, 1e-6);
  const Eigen::Matrix3d Rc = cam.T_cam_lidar.linear();
  EXPECT_LT((Rc * Rc.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(Rc.determinant(), 1.0, 1e-12);
  // LiDAR forward (x) is the camera's optical axis (z) to within a degree.
  EXPECT_GT((cam.T_cam_lidar.linear() * Eigen::Vector3d::UnitX()).z(), 0.9998);
  EXPECT_THROW(kittiRawCamera(c2c, v2c, 4), std::invalid_argument);
}

TEST(Calib, ImuToVelo) {
  const Eigen::Isometry3d T =
      kittiRawTveloImu(readCalibFile(rawDateDir() / "calib_imu_to_velo.txt"));
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(-0.8086759, 0.3195559, -0.7997231)));
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE((T * T.inverse()).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

TEST(Calib, OdometryCameras) {
  const CalibFile c = readCalibFile(semanticKittiSeq() / "calib.txt");
  const std::vector<core::Camera> cams = kittiOdometryCameras(c, 1241, 376);
  ASSERT_EQ(cams.size(), 4u);
  EXPECT_EQ(cams[2].name, "image_2");
  EXPECT_EQ(cams[2].width, 1241);
  EXPECT_DOUBLE_EQ(cams[2].P(0, 3), 45.38225);
  EXPECT_DOUBLE_EQ(cams[3].T_cam_lidar.translation().z(), -0.2921968648686);
  // A point 20 m ahead of the LiDAR lands near the image centre column of camera 2.
  const auto px = cams[2].project(Eigen::Vector3d(20, 0, 0));
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->u, 607.0 + 45.38 / 20.0, 10.0);
}

}  // namespace
}  // namespace unilips::io
