#include "unilips/core/camera.hpp"

namespace unilips::core {

std::optional<Pixel> Camera::project(const Eigen::Vector3d& p_lidar, double min_depth_m) const {
  const Eigen::Vector3d p_cam = T_cam_lidar * p_lidar;
  const Eigen::Vector3d uvw = P * p_cam.homogeneous();
  if (uvw.z() < min_depth_m) return std::nullopt;
  const Pixel px{uvw.x() / uvw.z(), uvw.y() / uvw.z(), uvw.z()};
  if (px.u < 0 || px.v < 0 || px.u >= width || px.v >= height) return std::nullopt;
  return px;
}

Eigen::Vector3d Camera::rayThrough(double u, double v) const {
  const Eigen::Vector3d d = K().inverse() * Eigen::Vector3d(u, v, 1.0);
  return d.normalized();
}

Eigen::Vector3d Camera::opticalCentre() const {
  return -(K().inverse() * P.col(3));
}

}  // namespace unilips::core
