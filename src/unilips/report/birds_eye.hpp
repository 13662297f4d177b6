#pragma once
// The bird's-eye view of a run: the map's points coloured by class (top-most point per pixel),
// the ego trajectory, each track's centre history as a trail and its boxes as oriented
// rectangles, a scale bar and a legend panel to the right of the map.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <vector>

#include "unilips/core/box.hpp"
#include "unilips/report/draw.hpp"

namespace unilips::report {

struct Trail {
  int track_id = -1;
  std::vector<Eigen::Vector2d> xy;  // m, world frame, in time order
};

struct BirdsEyeScene {
  std::span<const Eigen::Vector3f> points;  // m, world frame
  std::span<const uint16_t> labels;         // SemanticKITTI semantic id per point
  std::vector<Eigen::Vector2d> trajectory;  // m, ego positions in time order
  std::vector<core::Box3> boxes;            // world frame, drawn in their track's colour
  std::vector<Trail> trails;                // drawn in their track's colour
};

struct BirdsEyeSettings {
  // The view. Unset: fitted to the trajectory (to the trails and boxes without one, to the
  // map's points without these) grown by margin_m, the longer side max_side_px pixels.
  std::optional<BevView> view;
  int max_side_px = 1400;
  int min_side_px = 600;
  double margin_m = 40;
  int point_radius_px = 0;  // each point drawn as a (2 r + 1)^2 square
  cv::Scalar background{28, 28, 28};
  cv::Scalar trajectory_colour{255, 255, 255};
  int trajectory_thickness_px = 2;
  int box_thickness_px = 2;
  int trail_thickness_px = 1;
  bool scale_bar = true;
  int legend_width_px = 220;       // panel right of the map; 0 = no legend
  double legend_min_share = 1e-4;  // classes with fewer points are not listed
  cv::Scalar text_colour{235, 235, 235};
};

struct BirdsEye {
  // CV_8UC3: the map area (view.width_px x view.height_px) at the top left, the legend right of
  // it (the picture is taller than the map when the legend needs it)
  cv::Mat image;
  BevView view;  // pixel mapping of the map area (it starts at column 0)
};

BirdsEye renderBirdsEye(const BirdsEyeScene& scene, const BirdsEyeSettings& settings = {});

// The four corners of a box in the x-y plane: front-left, front-right, rear-right, rear-left
// (front = +length along yaw).
std::vector<Eigen::Vector2d> boxCorners(const core::Box3& box);

}  // namespace unilips::report
