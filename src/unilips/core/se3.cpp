#include "unilips/core/se3.hpp"

#include <cmath>

namespace unilips::core {

Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

namespace {

// Rodrigues' formula for a unit axis with sin and cos of the angle given, in the order of
// operations of Eigen::AngleAxisd::toRotationMatrix, so the same matrix to the bit (test:
// Se3.RotationFromSinCosIsAngleAxis).
Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double sin_a, double cos_a) {
  const Eigen::Vector3d sin_axis = sin_a * axis, cos1_axis = (1.0 - cos_a) * axis;
  Eigen::Matrix3d r;
  double tmp = cos1_axis.x() * axis.y();
  r(0, 1) = tmp - sin_axis.z();
  r(1, 0) = tmp + sin_axis.z();
  tmp = cos1_axis.x() * axis.z();
  r(0, 2) = tmp + sin_axis.y();
  r(2, 0) = tmp - sin_axis.y();
  tmp = cos1_axis.y() * axis.z();
  r(1, 2) = tmp - sin_axis.x();
  r(2, 1) = tmp + sin_axis.x();
  r.diagonal() = cos1_axis.cwiseProduct(axis).array() + cos_a;
  return r;
}

// expSO3 with a = |phi| and its sin and cos given.
Eigen::Matrix3d rotationOf(const Eigen::Vector3d& phi, double a, double sin_a, double cos_a) {
  if (a < 1e-12) return Eigen::Matrix3d::Identity() + hat(phi);
  return rotation(phi / a, sin_a, cos_a);
}

// leftJacobianSO3 with sin and cos of |phi| given.
Eigen::Matrix3d leftJacobian(const Eigen::Vector3d& phi, double a, double sin_a, double cos_a) {
  const Eigen::Matrix3d W = hat(phi);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  return Eigen::Matrix3d::Identity() + (1.0 - cos_a) / (a * a) * W +
         (a - sin_a) / (a * a * a) * W * W;
}

}  // namespace

Eigen::Matrix3d expSO3(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  return rotationOf(phi, a, std::sin(a), std::cos(a));
}

Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d leftJacobianSO3(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  return leftJacobian(phi, a, std::sin(a), std::cos(a));
}

Eigen::Isometry3d expSE3(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  // expSO3 and leftJacobianSO3 with one sin and cos between them (the deskew calls this per
  // point time stamp: for KITTI's, per point).
  const double a = phi.norm(), sin_a = std::sin(a), cos_a = std::cos(a);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationOf(phi, a, sin_a, cos_a);
  T.translation() = leftJacobian(phi, a, sin_a, cos_a) * rho;
  return T;
}

Vector6d logSE3(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d phi = logSO3(T.rotation());
  Vector6d xi;
  xi.head<3>() = leftJacobianSO3(phi).inverse() * T.translation();
  xi.tail<3>() = phi;
  return xi;
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  return a * expSE3(s * logSE3(a.inverse() * b));
}

Eigen::Isometry3d fromRollPitchYaw(double roll, double pitch, double yaw,
                                   const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace unilips::core
