#include "unilips/image/lifting.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "unilips/core/labels.hpp"

namespace unilips::image {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The points of a view that project into its image: index, integer pixel, camera depth (m),
// into the workspace's buffers.
void project(const std::vector<Eigen::Vector3f>& points, const CameraView& view, double min_depth_m,
             LiftWorkspace& ws) {
  const core::Camera& cam = *view.camera;
  const Eigen::Matrix<double, 3, 4> M = cam.P * (cam.T_cam_lidar * view.T_exposure_scan).matrix();
  ws.point.clear();
  ws.pixel.clear();
  ws.depth.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d h = M * points[i].cast<double>().homogeneous();
    // P's last row is (0 0 1 t): h.z() is the depth along the optical axis up to P(2,3), which
    // is 0 for rectified KITTI-style projections.
    if (!(h.z() > min_depth_m)) continue;
    const double u = h.x() / h.z(), v = h.y() / h.z();
    if (!(u >= 0 && v >= 0 && u < cam.width && v < cam.height)) continue;
    ws.point.push_back(static_cast<int>(i));
    ws.pixel.emplace_back(static_cast<int>(u), static_cast<int>(v));
    ws.depth.push_back(static_cast<float>(h.z()));
  }
}

// D of sparseDepth, into `D` (its buffer reused when it has the size already).
void fillSparseDepth(const std::vector<cv::Point>& pixels, const std::vector<float>& depth_m,
                     cv::Size size, cv::Mat& D) {
  D.create(size, CV_32FC1);
  D.setTo(cv::Scalar(kInf));
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    float& d = D.at<float>(pixels[k]);
    d = std::min(d, depth_m[k]);
  }
}

// Minimum filter of D over the non-zero cells of a (2h+1) x (2w+1) mask, into `out`.
void minFilter(const cv::Mat& D, const cv::Mat& mask, cv::Mat& out) {
  cv::erode(D, out, mask, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(kInf));
}

// Per-pixel hidden test of the configured rule: the minimum depths that must all be nearer than
// d - margin for a point of depth d to be hidden (any one group suffices).
struct Occluders {
  std::vector<std::vector<const cv::Mat*>> groups;  // hidden if, for some group, all are nearer
};

// The maps are D itself and min-filtered copies in `minima` (resized here, buffers reused).
Occluders occluders(const cv::Mat& D, int w, int h, VisibilityRule rule,
                    std::vector<cv::Mat>& minima) {
  Occluders o;
  if (minima.size() < 4) minima.resize(4);  // before any pointer into it is taken
  if (rule == VisibilityRule::kPaper) {
    minFilter(D, cv::Mat::ones(2 * h + 1, 2 * w + 1, CV_8U), minima[0]);
    o.groups.push_back({&minima[0]});
    return o;
  }
  const auto part = [&](cv::Rect r, cv::Mat& out) {
    cv::Mat m = cv::Mat::zeros(2 * h + 1, 2 * w + 1, CV_8U);
    m(r).setTo(1);
    minFilter(D, m, out);
    return &out;
  };
  o.groups.push_back({&D});  // a nearer point in the same pixel
  // Above and below within the point's own column and the columns next to it, left and right
  // within its own row and the rows next to it: the nearer scan line below a point on the road
  // (left-below and right-below) or a pole standing beside a point (above and below, two
  // columns away) do not cover it.
  const int cols = std::min(w, 1), rows = std::min(h, 1);
  if (h > 0)
    o.groups.push_back({part({w - cols, 0, 2 * cols + 1, h}, minima[0]),
                        part({w - cols, h + 1, 2 * cols + 1, h}, minima[1])});
  if (w > 0)
    o.groups.push_back({part({0, h - rows, w, 2 * rows + 1}, minima[2]),
                        part({w + 1, h - rows, w, 2 * rows + 1}, minima[3])});
  return o;
}

bool hidden(const Occluders& o, const cv::Point& px, float depth, float margin) {
  for (const auto& group : o.groups) {
    bool all = true;
    for (const cv::Mat* m : group) all = all && m->at<float>(px) + margin < depth;
    if (all) return true;
  }
  return false;
}

// Distance of a pixel to the nearest image border, pixels.
int borderDistance(const cv::Point& p, const core::Camera& cam) {
  return std::min({p.x, p.y, cam.width - 1 - p.x, cam.height - 1 - p.y});
}

}  // namespace

cv::Mat sparseDepth(const std::vector<cv::Point>& pixels, const std::vector<float>& depth_m,
                    cv::Size size) {
  cv::Mat D;
  fillSparseDepth(pixels, depth_m, size, D);
  return D;
}

LiftResult lift(const std::vector<Eigen::Vector3f>& points, const std::vector<CameraView>& views,
                const LiftingConfig& config) {
  LiftWorkspace workspace;
  return lift(points, views, config, workspace);
}

LiftResult lift(const std::vector<Eigen::Vector3f>& points, const std::vector<CameraView>& views,
                const LiftingConfig& config, LiftWorkspace& ws) {
  for (const auto& v : views) {
    if (!v.camera) throw std::invalid_argument("lifting: a camera view without a camera");
    if (v.labels.type() != CV_16UC1 || v.labels.cols != v.camera->width ||
        v.labels.rows != v.camera->height)
      throw std::invalid_argument("lifting: label map of " + v.camera->name +
                                  " is not CV_16UC1 of the camera's size");
  }
  const std::size_t n = points.size();
  LiftResult r;
  r.labels.assign(n, 0);
  r.view.assign(n, PointView::kOutside);
  r.camera.assign(n, -1);
  std::vector<int>& best_border = ws.best_border;  // border distance of the view that gave it
  best_border.assign(n, -1);
  const int w = std::max(0, config.neighbourhood_half_width_px);
  const int h = std::max(0, config.neighbourhood_half_height_px);
  const auto margin = static_cast<float>(config.visibility_margin_m);
  const auto margin_per_m = static_cast<float>(config.visibility_margin_per_m);
  for (std::size_t c = 0; c < views.size(); ++c) {
    const CameraView& view = views[c];
    project(points, view, config.min_depth_m, ws);
    Occluders occ;  // minimum depths over the window (or its parts)
    if (config.occlusion_mask) {
      fillSparseDepth(ws.pixel, ws.depth, view.labels.size(), ws.sparse_depth);
      occ = occluders(ws.sparse_depth, w, h, config.rule, ws.minima);
    }
    for (std::size_t k = 0; k < ws.point.size(); ++k) {
      const int i = ws.point[k];
      const cv::Point& px = ws.pixel[k];
      const float depth = ws.depth[k];
      const bool visible =
          !config.occlusion_mask || !hidden(occ, px, depth, margin + depth * margin_per_m);
      if (!visible) {
        if (r.view[i] == PointView::kOutside) r.view[i] = PointView::kOccluded;
        continue;
      }
      r.view[i] = PointView::kVisible;
      const int border = borderDistance(px, *view.camera);
      if (border <= best_border[i]) continue;
      best_border[i] = border;
      // A 2D segmenter cannot see motion: moving-* ids in a label map count as their class.
      r.labels[i] = core::toStatic(view.labels.at<uint16_t>(px));
      r.camera[i] = static_cast<int8_t>(c);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (r.view[i] != PointView::kOutside) ++r.inside;
    if (r.view[i] == PointView::kOccluded) ++r.occluded;
  }
  return r;
}

}  // namespace unilips::image
