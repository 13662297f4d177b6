#include "unilips/mapping/imu_preintegration.hpp"

#include <algorithm>

#include "unilips/core/se3.hpp"

namespace unilips::mapping {
namespace {

// Right Jacobian of SO(3), Jr(phi) = Jl(-phi) (Forster eq. 8).
Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& phi) {
  return core::leftJacobianSO3(-phi);
}

core::ImuSample lerp(const core::ImuSample& a, const core::ImuSample& b, double t) {
  const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  core::ImuSample out;
  out.t = t;
  out.gyro_rad_s = (1 - s) * a.gyro_rad_s + s * b.gyro_rad_s;
  out.accel_m_s2 = (1 - s) * a.accel_m_s2 + s * b.accel_m_s2;
  return out;
}

}  // namespace

void PreintegratedImu::integrate(const Eigen::Vector3d& gyro_rad_s,
                                 const Eigen::Vector3d& accel_m_s2, double dt,
                                 const ImuNoiseModel& noise) {
  const Eigen::Vector3d w = gyro_rad_s - bias.gyro_rad_s;
  const Eigen::Vector3d a = accel_m_s2 - bias.accel_m_s2;
  const Eigen::Matrix3d dR_step = core::expSO3(w * dt);
  // The specific force is rotated with the attitude at mid-step (midpoint rule).
  const Eigen::Matrix3d R = dR * core::expSO3(0.5 * w * dt);
  const Eigen::Matrix3d Ra_hat = R * core::hat(a);
  const Eigen::Matrix3d Jr = rightJacobian(w * dt);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();

  // Covariance of [dphi; dv; dp] (Forster eq. 62-63), discrete noise variance density^2 / dt.
  Matrix9d A = Matrix9d::Identity();
  A.block<3, 3>(0, 0) = dR_step.transpose();
  A.block<3, 3>(3, 0) = -Ra_hat * dt;
  A.block<3, 3>(6, 0) = -0.5 * Ra_hat * dt * dt;
  A.block<3, 3>(6, 3) = I * dt;
  Eigen::Matrix<double, 9, 3> Bg = Eigen::Matrix<double, 9, 3>::Zero(), Ba = Bg;
  Bg.block<3, 3>(0, 0) = Jr * dt;
  Ba.block<3, 3>(3, 0) = R * dt;
  Ba.block<3, 3>(6, 0) = 0.5 * R * dt * dt;
  const double var_g = noise.gyro_noise_rad_s_sqrt_hz * noise.gyro_noise_rad_s_sqrt_hz / dt;
  const double var_a = noise.accel_noise_m_s2_sqrt_hz * noise.accel_noise_m_s2_sqrt_hz / dt;
  covariance =
      A * covariance * A.transpose() + var_g * Bg * Bg.transpose() + var_a * Ba * Ba.transpose();

  // Bias Jacobians (Forster appendix B); position first, it uses the old velocity terms.
  dp_dba += dv_dba * dt - 0.5 * R * dt * dt;
  dp_dbg += dv_dbg * dt - 0.5 * Ra_hat * dR_dbg * dt * dt;
  dv_dba -= R * dt;
  dv_dbg -= Ra_hat * dR_dbg * dt;
  dR_dbg = dR_step.transpose() * dR_dbg - Jr * dt;

  dp += dv * dt + 0.5 * R * a * dt * dt;
  dv += R * a * dt;
  dR = dR * dR_step;
  dt_s += dt;
}

Eigen::Matrix3d PreintegratedImu::correctedRotation(const Eigen::Vector3d& gyro_bias) const {
  return dR * core::expSO3(dR_dbg * (gyro_bias - bias.gyro_rad_s));
}

Eigen::Vector3d PreintegratedImu::correctedVelocity(const ImuBias& b) const {
  return dv + dv_dbg * (b.gyro_rad_s - bias.gyro_rad_s) + dv_dba * (b.accel_m_s2 - bias.accel_m_s2);
}

Eigen::Vector3d PreintegratedImu::correctedPosition(const ImuBias& b) const {
  return dp + dp_dbg * (b.gyro_rad_s - bias.gyro_rad_s) + dp_dba * (b.accel_m_s2 - bias.accel_m_s2);
}

bool preintegrate(const std::vector<core::ImuSample>& imu, double t0_s, double t1_s,
                  const ImuBias& bias, const ImuNoiseModel& noise, PreintegratedImu& out) {
  out = PreintegratedImu{};
  out.bias = bias;
  if (t1_s <= t0_s || imu.size() < 2 || imu.front().t > t0_s || imu.back().t < t1_s) return false;
  auto it = std::upper_bound(imu.begin(), imu.end(), t0_s,
                             [](double t, const core::ImuSample& s) { return t < s.t; });
  if (it != imu.begin()) --it;
  for (; it + 1 != imu.end() && it->t < t1_s; ++it) {
    const double a = std::max(it->t, t0_s), b = std::min((it + 1)->t, t1_s);
    if (b <= a) continue;
    const core::ImuSample sa = lerp(*it, *(it + 1), a), sb = lerp(*it, *(it + 1), b);
    out.integrate(0.5 * (sa.gyro_rad_s + sb.gyro_rad_s), 0.5 * (sa.accel_m_s2 + sb.accel_m_s2),
                  b - a, noise);
  }
  return out.dt_s > 0;
}

ImuState predict(const ImuState& i, const PreintegratedImu& pre, const Eigen::Vector3d& g_world) {
  const double dt = pre.dt_s;
  ImuState j;
  j.R = i.R * pre.dR;
  j.v = i.v + g_world * dt + i.R * pre.dv;
  j.p = i.p + i.v * dt + 0.5 * g_world * dt * dt + i.R * pre.dp;
  return j;
}

}  // namespace unilips::mapping
