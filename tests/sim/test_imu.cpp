// Integrating the simulated IMU from the true initial state reproduces the true trajectory
// within the noise budget over a few seconds.
#include <gtest/gtest.h>

#include "sim_fixture.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/sim/imu.hpp"

using namespace unilips;
using sim::testing::SimFixture;

TEST(Imu, StrapdownIntegrationFollowsTheTrajectory) {
  auto& f = SimFixture::get();
  const sim::Trajectory& ego = f.world.ego;
  const double t0 = 0.5, t1 = 3.5;
  const auto imu = sim::simulateImu(ego, t0, t1, sim::ImuNoise{}, 42);
  ASSERT_EQ(imu.size(), 301u);
  Eigen::Matrix3d R = ego.pose(t0).rotation();
  Eigen::Vector3d p = ego.pose(t0).translation(), v = ego.motion(t0).velocity_world;
  const Eigen::Vector3d g(0, 0, -core::kGravity_m_s2);
  for (std::size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = imu[k + 1].t - imu[k].t;
    const Eigen::Vector3d w = 0.5 * (imu[k].gyro_rad_s + imu[k + 1].gyro_rad_s);
    const Eigen::Matrix3d R1 = R * core::expSO3(w * dt);
    const Eigen::Vector3d a = 0.5 * (R * imu[k].accel_m_s2 + R1 * imu[k + 1].accel_m_s2) + g;
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    R = R1;
  }
  const Eigen::Isometry3d truth = ego.pose(t1);
  const double travelled = (truth.translation() - ego.pose(t0).translation()).norm();
  ASSERT_GT(travelled, 15.0);
  // Budget over 3 s: accel bias 0.02 m/s^2 -> 0.09 m, gyro bias tilt -> ~0.05 m, white noise
  // -> ~0.05 m; allow 0.5 m. Without the noise the error is below 1 cm.
  EXPECT_LT((p - truth.translation()).norm(), 0.5);
  EXPECT_LT(core::logSO3(R.transpose() * truth.rotation()).norm(), 0.01);  // rad

  sim::ImuNoise none;
  none.accel_noise_m_s2 = none.gyro_noise_rad_s = none.accel_bias_m_s2 = none.gyro_bias_rad_s =
      none.accel_bias_walk = none.gyro_bias_walk = 0;
  const auto exact = sim::simulateImu(ego, t0, t1, none, 42);
  double diff = 0;
  for (std::size_t k = 0; k < imu.size(); ++k)
    diff += (imu[k].accel_m_s2 - exact[k].accel_m_s2).norm();
  EXPECT_GT(diff / imu.size(), 0.02);                              // the noise is really there
  EXPECT_NEAR(exact[0].accel_m_s2.z(), core::kGravity_m_s2, 0.5);  // gravity included
}
