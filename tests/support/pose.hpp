#pragma once
// Test poses: a position and a heading (yaw about z, then roll about x), in m and rad.
#include <Eigen/Geometry>

namespace unilips::test {

inline Eigen::Isometry3d pose(double x, double y, double z, double yaw, double roll) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

}  // namespace unilips::test
