#include "unilips/odometry/deskew.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "unilips/core/se3.hpp"

namespace unilips::odometry {

std::vector<Eigen::Vector3f> deskew(const core::PointCloud& cloud, const Eigen::Isometry3d& delta,
                                    double period_s, double t_ref_s) {
  std::vector<Eigen::Vector3f> out(cloud.xyz);
  if (!cloud.hasTime() || period_s <= 0) return out;
  const core::Vector6d xi = core::logSE3(delta);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 4096), [&](const auto& r) {
    // The points of one firing (a column of the sweep) share their time stamp and come one
    // after the other: the transform of the last time is kept and reused, which saves the
    // exponential (sin, cos and two 3x3 products) for all but one point of a column. The
    // transform is a function of the time alone, so the result is the same bit for bit.
    double t_last = 0;
    Eigen::Isometry3d T_last = Eigen::Isometry3d::Identity();
    bool have_last = false;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const double t = cloud.time_s[i];
      if (!have_last || t != t_last) {
        T_last = core::expSE3((t - t_ref_s) / period_s * xi);
        t_last = t;
        have_last = true;
      }
      out[i] = (T_last * cloud.xyz[i].cast<double>()).cast<float>();
    }
  });
  return out;
}

bool gyroRotation(const std::vector<core::ImuSample>& imu, double t_start_s, double period_s,
                  const Eigen::Matrix3d& R_lidar_imu, Eigen::Matrix3d& R_delta) {
  const double t_end = t_start_s + period_s;
  if (imu.size() < 2 || imu.front().t > t_start_s || imu.back().t < t_end) return false;
  auto it = std::upper_bound(imu.begin(), imu.end(), t_start_s,
                             [](double t, const core::ImuSample& s) { return t < s.t; });
  if (it != imu.begin()) --it;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // IMU frame at t_start -> now
  for (; it + 1 != imu.end() && it->t < t_end; ++it) {
    const double a = std::max(it->t, t_start_s), b = std::min((it + 1)->t, t_end);
    if (b <= a) continue;
    R = R * core::expSO3(0.5 * (it->gyro_rad_s + (it + 1)->gyro_rad_s) * (b - a));
  }
  R_delta = R_lidar_imu * R * R_lidar_imu.transpose();
  return true;
}

}  // namespace unilips::odometry
