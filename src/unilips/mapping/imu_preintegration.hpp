#pragma once
// IMU preintegration on the manifold (Forster et al., "On-Manifold Preintegration for Real-Time
// Visual-Inertial Odometry", T-RO 2017, §V-VI): gyro and accelerometer samples between two
// times summarised as the relative motion of the IMU body, independent of the unknown
// absolute states,
//   dR = prod Exp((w_k - bg) dt),  dv = sum dR_k (a_k - ba) dt,
//   dp = sum dv_k dt + 0.5 dR_k (a_k - ba) dt^2,
// with the covariance of [dphi; dv; dp] (eq. 62-63) and the first-order Jacobians with respect
// to the biases (appendix B), so that a change of bias does not need a re-integration:
//   dR(bg) = dR Exp(dR_dbg * (bg - bg0)), dv(b) = dv + dv_dbg (bg - bg0) + dv_dba (ba - ba0), ...
// The states it relates (Forster eq. 44): R_j = R_i dR, v_j = v_i + g dt + R_i dv,
//   p_j = p_i + v_i dt + 0.5 g dt^2 + R_i dp (R, p, v: IMU body in the world, g the world's
// gravity vector, accelerometer samples being specific force, gravity included).
// Samples are integrated with the midpoint of consecutive readings (the 10 Hz KITTI OXTS needs
// it); the interval ends are interpolated linearly between samples.
#include <Eigen/Core>
#include <vector>

#include "unilips/core/imu.hpp"

namespace unilips::mapping {

using Matrix9d = Eigen::Matrix<double, 9, 9>;

// Continuous-time noise of the IMU (white noise densities and bias random walks).
struct ImuNoiseModel {
  double gyro_noise_rad_s_sqrt_hz = 2e-4;       // rate noise density, rad/s/sqrt(Hz)
  double accel_noise_m_s2_sqrt_hz = 3e-3;       // specific-force noise density, m/s^2/sqrt(Hz)
  double gyro_bias_walk_rad_s2_sqrt_hz = 1e-4;  // gyro bias random walk, rad/s per sqrt(s)
  double accel_bias_walk_m_s3_sqrt_hz = 2e-3;   // accel bias random walk, m/s^2 per sqrt(s)
};

struct ImuBias {
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};

struct PreintegratedImu {
  double dt_s = 0;  // integrated time span
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();  // m/s, IMU frame at the start
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();  // m, IMU frame at the start
  Eigen::Matrix3d dR_dbg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dbg = Eigen::Matrix3d::Zero(), dv_dba = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dbg = Eigen::Matrix3d::Zero(), dp_dba = Eigen::Matrix3d::Zero();
  Matrix9d covariance = Matrix9d::Zero();  // of [dphi (rad); dv (m/s); dp (m)]
  ImuBias bias;                            // the linearisation point bg0, ba0

  // One step of dt_s with the raw readings gyro, accel held constant over it (the bias removed
  // is the linearisation point `bias`).
  void integrate(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s,
                 const ImuNoiseModel& noise);

  // First-order bias correction (Forster eq. 44).
  Eigen::Matrix3d correctedRotation(const Eigen::Vector3d& gyro_bias) const;
  Eigen::Vector3d correctedVelocity(const ImuBias& b) const;
  Eigen::Vector3d correctedPosition(const ImuBias& b) const;
};

// Preintegrates samples (IMU frame, log clock, sorted by time) over [t0_s, t1_s] from the
// linearisation bias. Returns false when the samples do not cover the interval (or t1 <= t0).
bool preintegrate(const std::vector<core::ImuSample>& imu, double t0_s, double t1_s,
                  const ImuBias& bias, const ImuNoiseModel& noise, PreintegratedImu& out);

// State j predicted from state i and a preintegration (world frame; bias = its linearisation).
struct ImuState {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world from IMU body
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      // m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      // m/s
};
ImuState predict(const ImuState& i, const PreintegratedImu& pre, const Eigen::Vector3d& g_world);

}  // namespace unilips::mapping
