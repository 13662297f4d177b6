#pragma once
// SE(3) helpers on Eigen::Isometry3d: exponential and logarithm maps with the twist ordered
// [rho (translation part, m); phi (rotation vector, rad)], and geodesic interpolation.
#include <Eigen/Geometry>

namespace unilips::core {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d hat(const Eigen::Vector3d& v);
Eigen::Matrix3d expSO3(const Eigen::Vector3d& phi);
Eigen::Vector3d logSO3(const Eigen::Matrix3d& R);
// Left Jacobian of SO(3): exp([rho; phi]) has translation J(phi) * rho.
Eigen::Matrix3d leftJacobianSO3(const Eigen::Vector3d& phi);

Eigen::Isometry3d expSE3(const Vector6d& xi);
Vector6d logSE3(const Eigen::Isometry3d& T);

// Constant-twist interpolation: a at s = 0, b at s = 1 (s outside [0, 1] extrapolates).
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s);

// Builds an isometry from a rotation (roll about x, pitch about y, yaw about z, applied as
// Rz(yaw) * Ry(pitch) * Rx(roll)) and a translation.
Eigen::Isometry3d fromRollPitchYaw(double roll, double pitch, double yaw, const Eigen::Vector3d& t);

}  // namespace unilips::core
