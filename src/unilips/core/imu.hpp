#pragma once
// One inertial measurement in the IMU body frame (x forward, y left, z up).
#include <Eigen/Core>

namespace unilips::core {

struct ImuSample {
  double t = 0;                                          // seconds, log clock
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();  // angular rate
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();  // specific force (gravity included)
};

inline constexpr double kGravity_m_s2 = 9.81;

}  // namespace unilips::core
