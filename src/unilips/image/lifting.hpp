#pragma once
// Occlusion-aware semantic lifting (§3.2): each scan is projected into every camera's label map
// L(u,v) with P and T_cam_lidar; D is the per-pixel depth of the projected LiDAR points (the
// nearest point per pixel). A point at pixel (u,v) with camera depth d is visible when
//     d <= min(D(N(u,v))) + margin                                             (paper, Eq. 1)
// with N(u,v) a (2w+1) x (2h+1) window around the pixel; only visible points take the label of
// their pixel. Points that project outside every image or behind every camera get no label.
//
// The paper's rule also drops visible points on surfaces seen at a grazing angle (road far ahead,
// facades along the street): their neighbours on the near side are more than the margin nearer.
// The `surrounded` rule (ours, selectable) counts a point as hidden only when nearer points lie
// on opposite sides of it within the window -- above and below (rows v-h..v-1 and v+1..v+h of
// columns u-1..u+1), or left and right (columns u-w..u-1 and u+1..u+w of rows v-1..v+1) -- or
// in its own pixel: an occluder in front of a point covers it, a receding surface or an object
// beside it only borders it.
//
// Labels are lifted as static classes: a moving-* id in a label map counts as its class (motion
// is the LiDAR branch's to find).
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

enum class VisibilityRule {
  kPaper,       // d <= min(D(N(u,v))) + margin
  kSurrounded,  // hidden only by nearer points on opposite sides (or in the same pixel)
};

struct LiftingConfig {
  bool occlusion_mask = true;  // false: every projected point takes its pixel's label
  // Default ours: on the simulated test drive the paper's rule (5 x 5 window) drops 2.7 % of
  // the points in view, of which 39 % are truly hidden; `surrounded` drops 0.6 %, 83 % truly
  // hidden. Both raise the lifted mIoU (BENCHMARK.md, "Lifting").
  VisibilityRule rule = VisibilityRule::kSurrounded;
  double visibility_margin_m = 0.5;  // the paper's 0.5 m
  // Ours: the margin grows with the point's depth d, margin + d * margin_per_m (0 = the paper's
  // constant margin); at long range the LiDAR's samples are too sparse to tell a gap in an
  // occluder from a covered point.
  double visibility_margin_per_m = 0.05;
  // N(u,v), half sizes in pixels (the paper does not give them; chosen by measurement on the
  // simulated benchmark, see BENCHMARK.md): window (2w+1) wide, (2h+1) tall.
  int neighbourhood_half_width_px = 1;
  int neighbourhood_half_height_px = 4;  // LiDAR rows lie ~4-6 px apart in a KITTI image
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

// Buffers of lift() kept from one call to the next (depth and minimum images, projections):
// a fresh allocation of their size costs more in first-touch page faults than the lifting itself
// on a virtual machine. One workspace per thread; the results do not depend on it.
struct LiftWorkspace {
  std::vector<int> point;
  std::vector<cv::Point> pixel;
  std::vector<float> depth;
  std::vector<int> best_border;
  cv::Mat sparse_depth;
  std::vector<cv::Mat> minima;  // the min-filtered depth maps of the visibility rule
};

// Throws std::invalid_argument when a view has no camera or a label map of the wrong size/type.
LiftResult lift(const std::vector<Eigen::Vector3f>& points, const std::vector<CameraView>& views,
                const LiftingConfig& config = {});
// The same, with the buffers of `workspace` (same result).
LiftResult lift(const std::vector<Eigen::Vector3f>& points, const std::vector<CameraView>& views,
                const LiftingConfig& config, LiftWorkspace& workspace);

// The per-pixel depth D of a set of projected points: CV_32FC1, +inf where no point falls.
// u, v: integer pixel of each point (already inside the image); depth_m: camera depth.
cv::Mat sparseDepth(const std::vector<cv::Point>& pixels, const std::vector<float>& depth_m,
                    cv::Size size);

}  // namespace unilips::image
