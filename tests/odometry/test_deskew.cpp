#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

namespace {

// Each point moved by its own exponential, as the deskew is specified.
Eigen::Vector3d exactDeskew(const core::PointCloud& cloud, std::size_t i,
                            const core::Vector6d& log_delta, double period, double t_ref) {
  const double s = (cloud.time_s[i] - t_ref) / period;
  return core::expSE3(s * log_delta) * cloud.xyz[i].cast<double>();
}

// A KITTI-like sweep: 64 rings of points at 0.5-1 x `range_m`, every point with a time of its own
// (from its azimuth), over several parallel chunks.
core::PointCloud sweep(double range_m, double period) {
  core::PointCloud cloud;
  for (int col = 0; col < 2000; ++col) {
    const double az = 2 * M_PI * col / 2000.0;
    for (int ring = 0; ring < 64; ++ring) {
      const double el = (-24.0 + 0.4 * ring) * M_PI / 180.0;
      const double r = range_m * (0.5 + 0.5 * ((col * 7 + ring * 13) % 100) / 100.0);
      const Eigen::Vector3d p(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                              r * std::sin(el));
      const double t = period * (col + ring / 64.0) / 2000.0;  // distinct per point
      cloud.push_back(p.cast<float>(), 0.f, static_cast<float>(t));
    }
  }
  return cloud;
}

}  // namespace

// The exponentials are sampled and interpolated: every point lands within a float's rounding
// of its own exponential (3.8 um half-spacing at 100 m; the interpolation adds under 1 um), for
// a slow sweep, a hard turn and a spinning sensor.
TEST(Deskew, EveryPointMatchesItsOwnExponential) {
  const double period = 0.1, t_ref = 0.05;
  const core::PointCloud cloud = sweep(100.0, period);
  for (const double yaw : {0.0, 0.0005, 0.003, 0.08, 0.6}) {
    core::Vector6d xi;
    xi << 1.5, -0.2, 0.05, 0.01 * yaw, -0.02 * yaw, yaw;  // 15 m/s with the yaw rate per sweep
    const Eigen::Isometry3d delta = core::expSE3(xi);
    const core::Vector6d log_delta = core::logSE3(delta);
    const auto out = odometry::deskew(cloud, delta, period, t_ref);
    ASSERT_EQ(out.size(), cloud.size());
    double worst = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Eigen::Vector3d exact = exactDeskew(cloud, i, log_delta, period, t_ref);
      // Half a float's spacing at the point's range, plus the interpolation's 1 um.
      const double tol =
          0.5 * std::ldexp(1.0, std::ilogb(exact.norm()) - 23) * std::sqrt(3.0) + 1e-6;
      worst = std::max(worst, (out[i].cast<double>() - exact).norm() / tol);
    }
    EXPECT_LE(worst, 1.0) << "yaw " << yaw;
  }
}

// Columns of points share a time stamp (the transform is then reused from the previous point)
// and stamps repeat after other ones: a point's result depends on its time alone, whatever its
// neighbours or the parallel chunk it falls in.
TEST(Deskew, APointsResultDependsOnItsTimeAlone) {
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
  ASSERT_EQ(out.size(), cloud.size());
  for (std::size_t i = 0; i < out.size(); i += 97) {
    core::PointCloud one = cloud;  // the same time span, point i alone at the front
    std::swap(one.xyz[0], one.xyz[i]);
    std::swap(one.time_s[0], one.time_s[i]);
    ASSERT_EQ(odometry::deskew(one, delta, period, t_ref)[0], out[i]) << i;
  }
}

// Times spread over many sweeps (a broken stamp), or not finite: the exact exponential per
// point, as specified (bit for bit), and NaN stays NaN.
TEST(Deskew, StrayTimesGetTheExactExponential) {
  core::Vector6d xi;
  xi << 1.0, 0.1, 0.0, 0.0, 0.0, 0.01;
  const Eigen::Isometry3d delta = core::expSE3(xi);
  const double period = 0.1, t_ref = 0.05;
  core::PointCloud cloud = sweep(30.0, period);
  cloud.time_s[5] = 7.0f;  // 70 sweeps away: no table
  const core::Vector6d log_delta = core::logSE3(delta);
  const auto out = odometry::deskew(cloud, delta, period, t_ref);
  for (std::size_t i = 0; i < out.size(); i += 31)
    ASSERT_EQ(out[i], exactDeskew(cloud, i, log_delta, period, t_ref).cast<float>()) << i;
  ASSERT_EQ(out[5], exactDeskew(cloud, 5, log_delta, period, t_ref).cast<float>());

  core::PointCloud with_nan = sweep(30.0, period);
  with_nan.time_s[3] = std::numeric_limits<float>::quiet_NaN();
  const auto out_nan = odometry::deskew(with_nan, delta, period, t_ref);
  EXPECT_TRUE(out_nan[3].array().isNaN().all());
  EXPECT_LT((out_nan[4].cast<double>() - exactDeskew(with_nan, 4, log_delta, period, t_ref)).norm(),
            1e-5);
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
