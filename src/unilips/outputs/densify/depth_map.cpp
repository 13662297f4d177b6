#include "unilips/outputs/densify/depth_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "unilips/core/simd_clones.hpp"

namespace unilips::densify {
namespace {

// The float pre-test of projectDepth over points[0, n): 1 where a point may land in the image
// (in front of the camera, inside it with a pixel to spare), 0 where it surely does not. A loop
// that vectorises (this file is compiled with -fno-trapping-math, CMakeLists.txt), with AVX2
// and AVX-512 copies picked at load time; its roundings differ from the double projection's by far
// less than the margins, so it keeps every point that one keeps.
UNILIPS_SIMD_CLONES void mayLand(const Eigen::Vector3f* points, std::size_t n,
                                 const Eigen::Matrix<float, 3, 4>& M, float min_depth, float width,
                                 float height, uint8_t* out) {
  const float m00 = M(0, 0), m01 = M(0, 1), m02 = M(0, 2), m03 = M(0, 3);
  const float m10 = M(1, 0), m11 = M(1, 1), m12 = M(1, 2), m13 = M(1, 3);
  const float m20 = M(2, 0), m21 = M(2, 1), m22 = M(2, 2), m23 = M(2, 3);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = points[i].x(), y = points[i].y(), z = points[i].z();
    const float hx = m00 * x + m01 * y + m02 * z + m03;
    const float hy = m10 * x + m11 * y + m12 * z + m13;
    const float hz = m20 * x + m21 * y + m22 * z + m23;
    // Every comparison evaluated (no short cut): the lanes select instead of branching.
    const bool outside =
        (hz > 0.05f) & ((hx < -hz) | (hy < -hz) | (hx > width * hz) | (hy > height * hz));
    out[i] = (hz > min_depth) & !outside ? 1 : 0;  // NaN: not in front
  }
}

}  // namespace

cv::Mat projectDepth(const std::vector<Eigen::Vector3f>& points, const core::Camera& camera,
                     double min_depth_m) {
  if (camera.width <= 0 || camera.height <= 0)
    throw std::invalid_argument("projectDepth: camera " + camera.name + " has no image size");
  cv::Mat depth = cv::Mat::zeros(camera.height, camera.width, CV_32F);
  // LiDAR point -> (u w, v w, w) in one 3x4 matrix; w is the KITTI depth.
  const Eigen::Matrix<double, 3, 4> M = camera.P * camera.T_cam_lidar.matrix();
  // A float pre-test rejects the points behind the camera or outside the image (most of a 360
  // deg frame) before the double projection decides: its margins (0.01 m, 1 px) lie orders of
  // magnitude above float rounding here, so it never rejects a point the double test keeps.
  const Eigen::Matrix<float, 3, 4> M_f = M.cast<float>();
  const auto min_depth_f = static_cast<float>(min_depth_m) - 0.01f;
  const auto width_f = static_cast<float>(camera.width) + 1.f,
             height_f = static_cast<float>(camera.height) + 1.f;
  // (u < -1, v < -1, u > width + 1 or v > height + 1 is outside), a chunk of points at a time.
  constexpr std::size_t kChunk = 1024;
  uint8_t may[kChunk];
  for (std::size_t first = 0; first < points.size(); first += kChunk) {
    const std::size_t m = std::min(kChunk, points.size() - first);
    mayLand(points.data() + first, m, M_f, min_depth_f, width_f, height_f, may);
    for (std::size_t k = 0; k < m; ++k) {
      if (!may[k]) continue;
      const Eigen::Vector3d h = M * points[first + k].cast<double>().homogeneous();
      if (!(h.z() > min_depth_m) || !std::isfinite(h.z())) continue;
      const double u = h.x() / h.z(), v = h.y() / h.z();
      if (!(u >= 0 && v >= 0 && u < camera.width && v < camera.height)) continue;
      float& d = depth.at<float>(static_cast<int>(v), static_cast<int>(u));
      const auto z = static_cast<float>(h.z());
      if (d == 0.f || z < d) d = z;
    }
  }
  return depth;
}

}  // namespace unilips::densify

namespace unilips::densify {

namespace {

// Min (or max) filter over a (2h+1)^2 window (OpenCV's erosion / dilation, separable for a
// rectangle; outside the image counts as no value); empty pixels (<= 0, NaN) take no part and a
// window without values gives +infinity (min) or 0 (max).
cv::Mat windowExtreme(const cv::Mat& depth, const cv::Mat& empty, int h, bool take_min) {
  cv::Mat values = depth.clone(), out;
  values.setTo(take_min ? std::numeric_limits<float>::infinity() : 0.f, empty);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * h + 1, 2 * h + 1));
  if (take_min)
    cv::erode(values, out, kernel);
  else
    cv::dilate(values, out, kernel);
  return out;
}

}  // namespace

std::size_t cullDepthImage(cv::Mat& depth, int half_window_px, double base_m, double alpha,
                           int edge_half_px) {
  if (depth.type() != CV_32FC1) throw std::invalid_argument("cullDepthImage: needs CV_32FC1");
  if (depth.empty() || (half_window_px <= 0 && edge_half_px <= 0)) return 0;
  cv::Mat empty;
  cv::compare(depth, 0.0, empty, cv::CMP_GT);
  cv::bitwise_not(empty, empty);  // NaN compares false: empty too
  const cv::Mat nearer =
      half_window_px > 0 ? windowExtreme(depth, empty, half_window_px, true) : cv::Mat();
  const cv::Mat farther =
      edge_half_px > 0 ? windowExtreme(depth, empty, edge_half_px, false) : cv::Mat();
  std::size_t cleared = 0;
  for (int v = 0; v < depth.rows; ++v) {
    float* d = depth.ptr<float>(v);
    const float* lo = nearer.empty() ? nullptr : nearer.ptr<float>(v);
    const float* hi = farther.empty() ? nullptr : farther.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (!(d[u] > 0)) continue;
      const auto tolerance = static_cast<float>(base_m + alpha * d[u]);
      if ((lo && lo[u] < d[u] - tolerance) || (hi && hi[u] > d[u] + tolerance)) {
        d[u] = 0;
        ++cleared;
      }
    }
  }
  return cleared;
}

}  // namespace unilips::densify
