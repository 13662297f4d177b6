#include "unilips/outputs/densify/depth_map.hpp"

#include <cmath>
#include <stdexcept>

namespace unilips::densify {

cv::Mat projectDepth(const std::vector<Eigen::Vector3f>& points, const core::Camera& camera,
                     double min_depth_m) {
  if (camera.width <= 0 || camera.height <= 0)
    throw std::invalid_argument("projectDepth: camera " + camera.name + " has no image size");
  cv::Mat depth = cv::Mat::zeros(camera.height, camera.width, CV_32F);
  // LiDAR point -> (u w, v w, w) in one 3x4 matrix; w is the KITTI depth.
  const Eigen::Matrix<double, 3, 4> M = camera.P * camera.T_cam_lidar.matrix();
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3d h = M * p.cast<double>().homogeneous();
    if (!(h.z() > min_depth_m) || !std::isfinite(h.z())) continue;
    const double u = h.x() / h.z(), v = h.y() / h.z();
    if (!(u >= 0 && v >= 0 && u < camera.width && v < camera.height)) continue;
    float& d = depth.at<float>(static_cast<int>(v), static_cast<int>(u));
    const auto z = static_cast<float>(h.z());
    if (d == 0.f || z < d) d = z;
  }
  return depth;
}

}  // namespace unilips::densify
