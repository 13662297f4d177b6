#pragma once
// A dense depth map above the raw one, colour-mapped on one depth scale (near warm, far cold),
// each with a title and its pixel coverage, and a colour bar in metres below. Empty pixels show
// the camera image darkened, when one is given, else black.
#include <opencv2/core.hpp>
#include <string>

namespace unilips::report {

struct DepthViewSettings {
  double max_depth_m = 80;   // the far end of the scale; deeper pixels take its colour
  int colormap = 20;         // cv::COLORMAP_TURBO (20); any cv::ColormapTypes value
  bool near_is_warm = true;  // the scale runs from the map's last colour (near) to its first
  int dilate_px = 0;  // each depth pixel also fills empty pixels within this many pixels (the
                      // nearest depth wins), so sparse points stay visible; 0 = off
  double image_brightness = 0.3;  // of the camera image under empty pixels
  int title_px = 34;
  int bar_height_px = 16;
  int bar_margin_px = 40;  // left and right of the colour bar
  double tick_m = 10;      // colour-bar ticks
  cv::Scalar background{20, 20, 20};
  cv::Scalar text_colour{235, 235, 235};
  std::string top_title = "dense depth (unilips)";
  std::string bottom_title = "raw scan depth";
};

struct DepthView {
  cv::Mat image;        // CV_8UC3
  cv::Rect top;         // the dense panel (the depth images' size)
  cv::Rect bottom;      // the raw panel
  cv::Rect colour_bar;  // 0 m at its left edge, max_depth_m at its right edge
};

// dense, raw: KITTI depth PNG images (CV_16UC1, depth x 256, 0 = none) or CV_32FC1 metres
// (<= 0 or not finite = none); either may be empty (its panel says "not available"), but not
// both. camera: CV_8UC3 of the same size, or empty. Throws std::invalid_argument on other types,
// different sizes or two empty images.
DepthView renderDepthView(const cv::Mat& dense, const cv::Mat& raw, const cv::Mat& camera,
                          const DepthViewSettings& settings = {});

// The colour of depth_m on the scale of the settings (what the colour bar shows).
cv::Vec3b depthColour(double depth_m, const DepthViewSettings& settings = {});

// Share of pixels with depth, 0..1 (either depth type).
double depthCoverage(const cv::Mat& depth);

}  // namespace unilips::report
