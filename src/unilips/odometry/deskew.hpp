#pragma once
// Motion compensation of a sweep: every point is moved from the sensor pose at its own time to
// the sensor pose at the frame's reference time, assuming a constant twist over the sweep.
#include <Eigen/Geometry>
#include <vector>

#include "unilips/core/imu.hpp"
#include "unilips/core/point_cloud.hpp"

namespace unilips::odometry {

// delta: the sensor's motion over one sweep period (pose at t + period in the frame at t).
// Points at time t_i (s since sweep start) are mapped by exp(((t_i - t_ref) / period) log(delta)),
// evaluated once per sweep at samples close enough that interpolating between them is off by
// under 5e-9 of the range plus 0.1 um (every point with a time of its own costs no exponential);
// times spread over more than four sweeps get the exponential per point.
// Returns the points in the sensor frame at t_ref; a cloud without times is returned as is.
std::vector<Eigen::Vector3f> deskew(const core::PointCloud& cloud, const Eigen::Isometry3d& delta,
                                    double period_s, double t_ref_s);

// Rotation-only motion from gyro samples: the sensor's rotation between the sweep start and
// period later, integrated from the IMU (in the IMU frame, converted by R_lidar_imu). Returns
// false when the samples do not cover [t_start, t_start + period].
bool gyroRotation(const std::vector<core::ImuSample>& imu, double t_start_s, double period_s,
                  const Eigen::Matrix3d& R_lidar_imu, Eigen::Matrix3d& R_delta);

}  // namespace unilips::odometry
