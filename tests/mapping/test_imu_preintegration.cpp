// IMU preintegration (Forster et al. T-RO 2017) against an analytically known motion: the body
// turns at a constant rate about a tilted axis while its position follows a closed-form curve,
// so specific force and angular rate are exact and the relative motion is known.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "unilips/core/se3.hpp"
#include "unilips/mapping/imu_preintegration.hpp"
#include "unilips/mapping/inertial_factor.hpp"

using namespace unilips;
using mapping::ImuBias;
using mapping::PreintegratedImu;

namespace {

const Eigen::Vector3d kG(0, 0, -core::kGravity_m_s2);
const Eigen::Vector3d kOmega(0.05, -0.1, 0.4);  // body rate, rad/s

Eigen::Matrix3d rotation(double t) {
  return core::expSO3(Eigen::Vector3d(0.1, 0.2, 0.3)) * core::expSO3(kOmega * t);
}
Eigen::Vector3d position(double t) {
  return {10 * t + 0.5 * std::sin(t), 3 * std::cos(0.7 * t), 0.2 * t * t};
}
Eigen::Vector3d velocity(double t) {
  return {10 + 0.5 * std::cos(t), -2.1 * std::sin(0.7 * t), 0.4 * t};
}
Eigen::Vector3d acceleration(double t) {
  return {-0.5 * std::sin(t), -1.47 * std::cos(0.7 * t), 0.4};
}

std::vector<core::ImuSample> samples(double rate_hz, double t1, const ImuBias& bias = {}) {
  std::vector<core::ImuSample> out;
  for (int k = 0; k * (1.0 / rate_hz) <= t1 + 1e-9; ++k) {
    core::ImuSample s;
    s.t = k / rate_hz;
    s.gyro_rad_s = kOmega + bias.gyro_rad_s;
    s.accel_m_s2 = rotation(s.t).transpose() * (acceleration(s.t) - kG) + bias.accel_m_s2;
    out.push_back(s);
  }
  return out;
}

mapping::ImuState state(double t) {
  return {rotation(t), position(t), velocity(t)};
}

double rotationError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return core::logSO3(a.transpose() * b).norm();
}

}  // namespace

TEST(ImuPreintegration, PredictsTheAnalyticMotion) {
  // 0.5 s between keyframes (the mapping's spacing), interval ends between samples.
  const double t0 = 0.133, t1 = 0.637;
  for (const double rate_hz : {100.0, 10.0}) {
    PreintegratedImu pre;
    ASSERT_TRUE(mapping::preintegrate(samples(rate_hz, 2.0), t0, t1, {}, {}, pre));
    EXPECT_NEAR(pre.dt_s, t1 - t0, 1e-12);
    const mapping::ImuState j = mapping::predict(state(t0), pre, kG);
    const mapping::ImuState truth = state(t1);
    std::printf("%.0f Hz: rotation %.2e rad, velocity %.2e m/s, position %.2e m\n", rate_hz,
                rotationError(j.R, truth.R), (j.v - truth.v).norm(), (j.p - truth.p).norm());
    // Constant rate: the rotation is exact; the midpoint rule leaves O(dt^2) errors.
    EXPECT_LT(rotationError(j.R, truth.R), 1e-9);
    EXPECT_LT((j.v - truth.v).norm(), rate_hz > 50 ? 1e-4 : 1e-2);
    EXPECT_LT((j.p - truth.p).norm(), rate_hz > 50 ? 1e-4 : 2e-3);
  }
}

TEST(ImuPreintegration, RefusesUncoveredIntervals) {
  PreintegratedImu pre;
  const auto imu = samples(100, 1.0);
  EXPECT_FALSE(mapping::preintegrate(imu, 0.5, 1.5, {}, {}, pre));
  EXPECT_FALSE(mapping::preintegrate(imu, 0.5, 0.5, {}, {}, pre));
  EXPECT_FALSE(mapping::preintegrate({}, 0.0, 0.5, {}, {}, pre));
}

TEST(ImuPreintegration, FirstOrderBiasCorrectionMatchesReintegration) {
  ImuBias bias;
  bias.gyro_rad_s = Eigen::Vector3d(0.002, -0.003, 0.001);
  bias.accel_m_s2 = Eigen::Vector3d(0.05, -0.02, 0.04);
  const auto imu = samples(100, 2.0, bias);
  PreintegratedImu at_zero, exact;
  ASSERT_TRUE(mapping::preintegrate(imu, 0.2, 0.7, {}, {}, at_zero));
  ASSERT_TRUE(mapping::preintegrate(imu, 0.2, 0.7, bias, {}, exact));
  // Without the correction the bias shows; with it only second-order terms remain.
  const double raw_R = rotationError(at_zero.dR, exact.dR), raw_v = (at_zero.dv - exact.dv).norm(),
               raw_p = (at_zero.dp - exact.dp).norm();
  const double R = rotationError(at_zero.correctedRotation(bias.gyro_rad_s), exact.dR),
               v = (at_zero.correctedVelocity(bias) - exact.dv).norm(),
               p = (at_zero.correctedPosition(bias) - exact.dp).norm();
  std::printf(
      "bias error: rotation %.1e -> %.1e rad, velocity %.1e -> %.1e m/s, position %.1e -> "
      "%.1e m\n",
      raw_R, R, raw_v, v, raw_p, p);
  EXPECT_GT(raw_p, 3e-3);
  EXPECT_LT(R, 1e-3 * raw_R);
  EXPECT_LT(v, 5e-3 * raw_v);
  EXPECT_LT(p, 5e-3 * raw_p);
  // ... and the bias-corrected prediction is the true motion.
  const mapping::ImuState truth = state(0.7);
  EXPECT_LT((exact.dp - state(0.2).R.transpose() *
                            (truth.p - position(0.2) - velocity(0.2) * 0.5 - 0.5 * kG * 0.25))
                .norm(),
            1e-4);
}

// The propagated covariance against the spread of Monte-Carlo integrations of noisy samples.
TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  mapping::ImuNoiseModel noise;
  noise.gyro_noise_rad_s_sqrt_hz = 2e-3;
  noise.accel_noise_m_s2_sqrt_hz = 3e-2;
  const double rate_hz = 100, dt = 1 / rate_hz;
  const auto clean = samples(rate_hz, 1.0);
  PreintegratedImu nominal;
  ASSERT_TRUE(mapping::preintegrate(clean, 0.0, 1.0, {}, noise, nominal));
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  const int runs = 400;
  Eigen::Matrix<double, 9, 1> sum_sq = Eigen::Matrix<double, 9, 1>::Zero();
  for (int r = 0; r < runs; ++r) {
    // Per-step noise: each midpoint step takes one discrete sample of variance density^2 / dt.
    PreintegratedImu pre;
    for (std::size_t k = 0; k + 1 < clean.size(); ++k) {
      const Eigen::Vector3d ng(n01(rng), n01(rng), n01(rng)), na(n01(rng), n01(rng), n01(rng));
      pre.integrate(0.5 * (clean[k].gyro_rad_s + clean[k + 1].gyro_rad_s) +
                        noise.gyro_noise_rad_s_sqrt_hz / std::sqrt(dt) * ng,
                    0.5 * (clean[k].accel_m_s2 + clean[k + 1].accel_m_s2) +
                        noise.accel_noise_m_s2_sqrt_hz / std::sqrt(dt) * na,
                    dt, noise);
    }
    Eigen::Matrix<double, 9, 1> e;
    e << core::logSO3(nominal.dR.transpose() * pre.dR), pre.dv - nominal.dv, pre.dp - nominal.dp;
    sum_sq += e.cwiseAbs2();
  }
  for (int k = 0; k < 9; ++k) {
    const double mc = sum_sq[k] / runs, predicted = nominal.covariance(k, k);
    EXPECT_NEAR(mc / predicted, 1.0, 0.25) << "component " << k;
  }
}

// The Ceres residual vanishes at the true states, lever arm included, and sees a wrong velocity.
TEST(InertialFactor, ZeroAtTheTruthWithALeverArm) {
  Eigen::Isometry3d T_lidar_imu = core::fromRollPitchYaw(0.01, -0.02, 0.03, {0.8, -0.3, -0.9});
  PreintegratedImu pre;
  ASSERT_TRUE(mapping::preintegrate(samples(100, 2.0), 0.3, 0.8, {}, {}, pre));
  auto lidar = [&](double t) {
    Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
    T_world_imu.linear() = rotation(t);
    T_world_imu.translation() = position(t);
    return Eigen::Isometry3d(T_world_imu * T_lidar_imu.inverse());
  };
  const auto r = mapping::inertialResidual(pre, T_lidar_imu, lidar(0.3), velocity(0.3), {},
                                           lidar(0.8), velocity(0.8), kG);
  EXPECT_LT(r.norm(), 1e-4) << r.transpose();
  const auto r_bad =
      mapping::inertialResidual(pre, T_lidar_imu, lidar(0.3), velocity(0.3), {}, lidar(0.8),
                                velocity(0.8) + Eigen::Vector3d(0.1, 0, 0), kG);
  EXPECT_NEAR(r_bad.segment<3>(3).norm(), 0.1, 1e-3);
}
