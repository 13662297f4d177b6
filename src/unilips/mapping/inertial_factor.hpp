#pragma once
// The IMU preintegration residual between two keyframes of the pose graph (Forster et al.
// T-RO 2017, eq. 45), on the graph's LiDAR poses: with T_world_imu = T_world_lidar * T_lidar_imu,
//   r_R = Log(dR(bg_i)^T R_i^T R_j)                                   (2 vec(q) form, rad)
//   r_v = R_i^T (v_j - v_i - g dt) - dv(b_i)                           (m/s)
//   r_p = R_i^T (p_j - p_i - v_i dt - 0.5 g dt^2) - dp(b_i)            (m)
// whitened with the preintegration covariance (plus floors). R, p: the IMU body in the world; v
// its velocity; b_i = [bg; ba] the bias of keyframe i; g = gravity_m_s2 * u, u a unit vector (the
// gravity direction in the world, a 2-DoF parameter on ceres::SphereManifold<3>).
// Parameter blocks: q_i(4, Eigen order x y z w), t_i(3), v_i(3), b_i(6), q_j(4), t_j(3), v_j(3),
// u(3). The bias random walk between consecutive keyframes and a prior on a bias are separate
// residuals (biasWalkCost, biasPriorCost).
#include <Eigen/Geometry>

#include "unilips/mapping/imu_preintegration.hpp"

namespace ceres {
class CostFunction;
}

namespace unilips::mapping {

// Standard deviations added (in quadrature) to the preintegration's own covariance: model error
// of sampling, clock alignment and the LiDAR poses' interpolation (the 10 Hz KITTI OXTS).
struct InertialFloor {
  double rotation_rad = 2e-4;
  double velocity_m_s = 5e-3;
  double position_m = 5e-3;
};

// Whitening of a preintegration: upper-triangular U with U^T U = inverse(covariance + floor^2).
Matrix9d inertialSqrtInformation(const PreintegratedImu& pre, const InertialFloor& floor);

ceres::CostFunction* inertialCost(const PreintegratedImu& pre, const Eigen::Isometry3d& T_lidar_imu,
                                  double gravity_m_s2, const Matrix9d& sqrt_information);

// Random walk b_j - b_i over dt_s, weighted by the walks of `noise` (parameter blocks b_i, b_j).
ceres::CostFunction* biasWalkCost(double dt_s, const ImuNoiseModel& noise);

// b - prior over sigma per axis (parameter block b).
ceres::CostFunction* biasPriorCost(const ImuBias& prior, double sigma_gyro_rad_s,
                                   double sigma_accel_m_s2);

// The unwhitened residual [r_R; r_v; r_p] at given states (for tests and diagnostics).
Eigen::Matrix<double, 9, 1> inertialResidual(const PreintegratedImu& pre,
                                             const Eigen::Isometry3d& T_lidar_imu,
                                             const Eigen::Isometry3d& T_world_lidar_i,
                                             const Eigen::Vector3d& v_i, const ImuBias& b_i,
                                             const Eigen::Isometry3d& T_world_lidar_j,
                                             const Eigen::Vector3d& v_j,
                                             const Eigen::Vector3d& g_world);

}  // namespace unilips::mapping
