#include "unilips/mapping/inertial_factor.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace unilips::mapping {
namespace {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

struct InertialError {
  InertialError(const PreintegratedImu& p, const Eigen::Isometry3d& T_lidar_imu, double g_m_s2,
                const Matrix9d& sqrt_information)
      : pre(p),
        q_dR(Eigen::Quaterniond(p.dR).normalized()),
        q_lidar_imu(Eigen::Quaterniond(T_lidar_imu.rotation()).normalized()),
        p_lidar_imu(T_lidar_imu.translation()),
        gravity_m_s2(g_m_s2),
        sqrt_info(sqrt_information) {}

  template <typename T>
  bool operator()(const T* qi_p, const T* ti_p, const T* vi_p, const T* bi_p, const T* qj_p,
                  const T* tj_p, const T* vj_p, const T* u_p, T* res_p) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qi(qi_p), qj(qj_p);
    const Eigen::Map<const Vec3<T>> ti(ti_p), tj(tj_p), vi(vi_p), vj(vj_p), bg(bi_p), ba(bi_p + 3),
        u(u_p);
    const Eigen::Quaternion<T> q_li = q_lidar_imu.template cast<T>();
    const Vec3<T> p_li = p_lidar_imu.template cast<T>();
    // IMU body poses in the world.
    const Eigen::Quaternion<T> Ri = qi * q_li, Rj = qj * q_li;
    const Vec3<T> pi = ti + qi * p_li, pj = tj + qj * p_li;
    const Vec3<T> dbg = bg - pre.bias.gyro_rad_s.template cast<T>();
    const Vec3<T> dba = ba - pre.bias.accel_m_s2.template cast<T>();
    const T dt = T(pre.dt_s);
    const Vec3<T> g = T(gravity_m_s2) * u;

    // Bias-corrected rotation dR Exp(dR_dbg dbg) as a quaternion.
    const Vec3<T> phi = pre.dR_dbg.template cast<T>() * dbg;
    T q_corr_wxyz[4];
    ceres::AngleAxisToQuaternion(phi.data(), q_corr_wxyz);
    const Eigen::Quaternion<T> q_corr(q_corr_wxyz[0], q_corr_wxyz[1], q_corr_wxyz[2],
                                      q_corr_wxyz[3]);
    const Eigen::Quaternion<T> q_meas = q_dR.template cast<T>() * q_corr;
    Eigen::Quaternion<T> q_err = q_meas.conjugate() * (Ri.conjugate() * Rj);
    if (q_err.w() < T(0)) q_err.coeffs() = -q_err.coeffs();

    const Vec3<T> dv = pre.dv.template cast<T>() + pre.dv_dbg.template cast<T>() * dbg +
                       pre.dv_dba.template cast<T>() * dba;
    const Vec3<T> dp = pre.dp.template cast<T>() + pre.dp_dbg.template cast<T>() * dbg +
                       pre.dp_dba.template cast<T>() * dba;
    const Eigen::Quaternion<T> Ri_inv = Ri.conjugate();
    Eigen::Map<Eigen::Matrix<T, 9, 1>> res(res_p);
    res.template segment<3>(0) = T(2.0) * q_err.vec();
    res.template segment<3>(3) = Ri_inv * Vec3<T>(vj - vi - g * dt) - dv;
    res.template segment<3>(6) = Ri_inv * Vec3<T>(pj - pi - vi * dt - T(0.5) * g * dt * dt) - dp;
    res.applyOnTheLeft(sqrt_info.template cast<T>());
    return true;
  }

  PreintegratedImu pre;
  Eigen::Quaterniond q_dR, q_lidar_imu;
  Eigen::Vector3d p_lidar_imu;
  double gravity_m_s2;
  Matrix9d sqrt_info;
};

struct BiasDifference {
  Eigen::Matrix<double, 6, 1> inv_sigma;
  template <typename T>
  bool operator()(const T* bi, const T* bj, T* res) const {
    for (int k = 0; k < 6; ++k) res[k] = (bj[k] - bi[k]) * T(inv_sigma[k]);
    return true;
  }
};

struct BiasPrior {
  Eigen::Matrix<double, 6, 1> prior, inv_sigma;
  template <typename T>
  bool operator()(const T* b, T* res) const {
    for (int k = 0; k < 6; ++k) res[k] = (b[k] - T(prior[k])) * T(inv_sigma[k]);
    return true;
  }
};

}  // namespace

Matrix9d inertialSqrtInformation(const PreintegratedImu& pre, const InertialFloor& floor) {
  Matrix9d cov = 0.5 * (pre.covariance + pre.covariance.transpose());
  for (int k = 0; k < 3; ++k) {
    cov(k, k) += floor.rotation_rad * floor.rotation_rad;
    cov(3 + k, 3 + k) += floor.velocity_m_s * floor.velocity_m_s;
    cov(6 + k, 6 + k) += floor.position_m * floor.position_m;
  }
  const Eigen::LLT<Matrix9d> llt(cov.inverse());
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("inertial factor: covariance is not positive definite");
  return llt.matrixU();
}

ceres::CostFunction* inertialCost(const PreintegratedImu& pre, const Eigen::Isometry3d& T_lidar_imu,
                                  double gravity_m_s2, const Matrix9d& sqrt_information) {
  return new ceres::AutoDiffCostFunction<InertialError, 9, 4, 3, 3, 6, 4, 3, 3, 3>(
      new InertialError(pre, T_lidar_imu, gravity_m_s2, sqrt_information));
}

ceres::CostFunction* biasWalkCost(double dt_s, const ImuNoiseModel& noise) {
  const double s = std::sqrt(std::max(dt_s, 1e-6));
  auto* f = new BiasDifference;
  f->inv_sigma.head<3>().setConstant(1.0 / (noise.gyro_bias_walk_rad_s2_sqrt_hz * s));
  f->inv_sigma.tail<3>().setConstant(1.0 / (noise.accel_bias_walk_m_s3_sqrt_hz * s));
  return new ceres::AutoDiffCostFunction<BiasDifference, 6, 6, 6>(f);
}

ceres::CostFunction* biasPriorCost(const ImuBias& prior, double sigma_gyro_rad_s,
                                   double sigma_accel_m_s2) {
  auto* f = new BiasPrior;
  f->prior << prior.gyro_rad_s, prior.accel_m_s2;
  f->inv_sigma.head<3>().setConstant(1.0 / sigma_gyro_rad_s);
  f->inv_sigma.tail<3>().setConstant(1.0 / sigma_accel_m_s2);
  return new ceres::AutoDiffCostFunction<BiasPrior, 6, 6>(f);
}

Eigen::Matrix<double, 9, 1> inertialResidual(const PreintegratedImu& pre,
                                             const Eigen::Isometry3d& T_lidar_imu,
                                             const Eigen::Isometry3d& T_world_lidar_i,
                                             const Eigen::Vector3d& v_i, const ImuBias& b_i,
                                             const Eigen::Isometry3d& T_world_lidar_j,
                                             const Eigen::Vector3d& v_j,
                                             const Eigen::Vector3d& g_world) {
  const double g = g_world.norm();
  const InertialError f(pre, T_lidar_imu, g, Matrix9d::Identity());
  const Eigen::Quaterniond qi(T_world_lidar_i.rotation()), qj(T_world_lidar_j.rotation());
  const Eigen::Vector3d ti = T_world_lidar_i.translation(), tj = T_world_lidar_j.translation();
  const Eigen::Vector3d u = g_world / g;
  Eigen::Matrix<double, 6, 1> b;
  b << b_i.gyro_rad_s, b_i.accel_m_s2;
  Eigen::Matrix<double, 9, 1> r;
  f(qi.coeffs().data(), ti.data(), v_i.data(), b.data(), qj.coeffs().data(), tj.data(), v_j.data(),
    u.data(), r.data());
  return r;
}

}  // namespace unilips::mapping
