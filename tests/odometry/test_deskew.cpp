#include <gtest/gtest.h>

#include "unilips/core/se3.hpp"
#include "unilips/odometry/deskew.hpp"

using namespace unilips;

// Points measured while the sensor moves with a constant twist come back to one frame.
TEST(Deskew, UndoesConstantTwistMotion) {
  core::Vector6d xi;
  xi << 1.0, 0.05, 0.0, 0.0, 0.0, 0.08;  // one sweep: 1 m forward, 0.08 rad yaw
  const Eigen::Isometry3d delta = core::expSE3(xi);
  const double period = 0.1, t_ref = 0.05;
  core::PointCloud cloud;
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i < 100; ++i) {
    const double t = period * i / 99.0;
    const Eigen::Vector3d p_ref(10.0 + i * 0.1, -5.0 + i * 0.05, 1.0);  // in the t_ref frame
    // Sensor pose at t relative to t_ref: exp((t - t_ref) / period * xi).
    const Eigen::Isometry3d T_ref_t = core::expSE3((t - t_ref) / period * xi);
    cloud.push_back((T_ref_t.inverse() * p_ref).cast<float>(), 0.f, static_cast<float>(t));
    truth.push_back(p_ref);
  }
  const auto out = odometry::deskew(cloud, delta, period, t_ref);
  for (std::size_t i = 0; i < out.size(); ++i)
    EXPECT_LT((out[i].cast<double>() - truth[i]).norm(), 1e-4) << i;
}

// Columns of points share a time stamp (the transform is then reused from the previous point),
// stamps repeat after other ones, and the cloud spans several parallel chunks: every point is
// exactly what the per-point formula gives.
TEST(Deskew, SharedTimeStampsGiveThePerPointResultBitForBit) {
  core::Vector6d xi;
  xi << 1.2, -0.1, 0.02, 0.01, -0.02, 0.15;
  const Eigen::Isometry3d delta = core::expSE3(xi);
  const double period = 0.1, t_ref = 0.05;
  core::PointCloud cloud;
  for (int i = 0; i < 20000; ++i) {
    const int column = i / 32;  // 32 points per firing
    const float t = (i % 1000 == 999) ? 0.01f : static_cast<float>(period * (column % 500) / 500);
    cloud.push_back(Eigen::Vector3f(10.f + 0.001f * i, -3.f + 0.0005f * i, 0.3f * (i % 32)), 0.f,
                    t);
  }
  const auto out = odometry::deskew(cloud, delta, period, t_ref);
  const core::Vector6d log_delta = core::logSE3(delta);
  ASSERT_EQ(out.size(), cloud.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double s = (cloud.time_s[i] - t_ref) / period;
    const Eigen::Vector3f expected =
        (core::expSE3(s * log_delta) * cloud.xyz[i].cast<double>()).cast<float>();
    ASSERT_EQ(out[i], expected) << i;
  }
}

TEST(Deskew, GyroRotationIntegratesAConstantRate) {
  std::vector<core::ImuSample> imu;
  for (int k = 0; k <= 40; ++k)
    imu.push_back({k * 0.01, Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d::Zero()});
  Eigen::Matrix3d R;
  ASSERT_TRUE(odometry::gyroRotation(imu, 0.105, 0.1, Eigen::Matrix3d::Identity(), R));
  EXPECT_NEAR(Eigen::AngleAxisd(R).angle(), 0.05, 1e-9);
  EXPECT_FALSE(odometry::gyroRotation(imu, 0.35, 0.1, Eigen::Matrix3d::Identity(), R));
}
