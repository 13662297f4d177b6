#include "unilips/outputs/densify/depth_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

namespace unilips::densify {

std::size_t cullDepthImage(cv::Mat& depth, int half_window_px, double base_m, double alpha) {
  if (depth.type() != CV_32FC1) throw std::invalid_argument("cullDepthImage: needs CV_32FC1");
  if (half_window_px <= 0 || depth.empty()) return 0;
  const int rows = depth.rows, cols = depth.cols, h = half_window_px;
  constexpr float kNone = std::numeric_limits<float>::infinity();
  // Separable min filter (rows, then columns) of the depth with empty pixels as +infinity.
  cv::Mat row_min(rows, cols, CV_32FC1), window_min(rows, cols, CV_32FC1);
  for (int v = 0; v < rows; ++v) {
    const float* d = depth.ptr<float>(v);
    float* o = row_min.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      float m = kNone;
      for (int k = std::max(0, u - h); k <= std::min(cols - 1, u + h); ++k)
        if (d[k] > 0) m = std::min(m, d[k]);
      o[u] = m;
    }
  }
  for (int v = 0; v < rows; ++v) {
    float* o = window_min.ptr<float>(v);
    for (int u = 0; u < cols; ++u) o[u] = kNone;
    for (int k = std::max(0, v - h); k <= std::min(rows - 1, v + h); ++k) {
      const float* r = row_min.ptr<float>(k);
      for (int u = 0; u < cols; ++u) o[u] = std::min(o[u], r[u]);
    }
  }
  std::size_t cleared = 0;
  for (int v = 0; v < rows; ++v) {
    float* d = depth.ptr<float>(v);
    const float* m = window_min.ptr<float>(v);
    for (int u = 0; u < cols; ++u)
      if (d[u] > 0 && m[u] < d[u] - static_cast<float>(base_m + alpha * d[u])) {
        d[u] = 0;
        ++cleared;
      }
  }
  return cleared;
}

}  // namespace unilips::densify
