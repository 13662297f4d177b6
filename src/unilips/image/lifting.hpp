#pragma once
// Occlusion-aware semantic lifting (§3.2): each scan is projected into every camera's label map
// L(u,v) with P and T_cam_lidar; D is the per-pixel depth of the projected LiDAR points (the
// nearest point per pixel). A point at pixel (u,v) with camera depth d is visible when
//     d <= min(D(N(u,v))) + margin                                             (paper, Eq. 1)
// with N(u,v) a (2w+1) x (2h+1) window around the pixel; only visible points take the label of
// their pixel. Points that project outside every image or behind every camera get no label.
//
// Several cameras: a point visible in more than one view takes the label of the view in which
// it lies farthest from the image border (the most central view, where the segmenter saw the
// most context); a point occluded in one view and visible in another counts as visible.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "unilips/core/camera.hpp"

namespace unilips::image {

struct LiftingConfig {
  bool occlusion_mask = true;         // false: every projected point takes its pixel's label
  double visibility_margin_m = 0.5;   // the paper's 0.5 m
  // N(u,v), half sizes in pixels (the paper does not give them; chosen by measurement on the
  // simulated benchmark, see BENCHMARK.md): window (2w+1) wide, (2h+1) tall.
  int neighbourhood_half_width_px = 2;
  int neighbourhood_half_height_px = 2;
  double min_depth_m = 0.5;  // points nearer than this to a camera's image plane are not lifted
};

// One camera's label map for one scan.
struct CameraView {
  const core::Camera* camera = nullptr;
  cv::Mat labels;  // CV_16UC1 SemanticKITTI ids, camera->width x camera->height (0 = none)
  // Scan frame -> LiDAR frame at the image's exposure time (ego-motion between the scan's
  // reference time and the exposure; identity when they coincide).
  Eigen::Isometry3d T_exposure_scan = Eigen::Isometry3d::Identity();
};

enum class PointView : uint8_t {
  kOutside = 0,   // in no image (outside the bounds or behind the camera)
  kVisible = 1,   // visible in at least one view: takes that view's label
  kOccluded = 2,  // in at least one image, but behind a nearer surface in all of them
};

struct LiftResult {
  std::vector<uint16_t> labels;  // per point, SemanticKITTI id; 0 = no label
  std::vector<PointView> view;   // per point
  std::vector<int8_t> camera;    // per point, index of the view that gave the label; -1 none
  std::size_t inside = 0;        // points in at least one image
  std::size_t occluded = 0;      // of those, dropped by the visibility test
};

// Throws std::invalid_argument when a view has no camera or a label map of the wrong size/type.
LiftResult lift(const std::vector<Eigen::Vector3f>& points, const std::vector<CameraView>& views,
                const LiftingConfig& config = {});

// The per-pixel depth D of a set of projected points: CV_32FC1, +inf where no point falls.
// u, v: integer pixel of each point (already inside the image); depth_m: camera depth.
cv::Mat sparseDepth(const std::vector<cv::Point>& pixels, const std::vector<float>& depth_m,
                    cv::Size size);

}  // namespace unilips::image
