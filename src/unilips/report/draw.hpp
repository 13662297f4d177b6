#pragma once
// Shared drawing helpers of the report pictures: the SemanticKITTI colour palette, track
// colours, text, legends and the bird's-eye pixel mapping. All colours are OpenCV BGR.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

namespace unilips::report {

// The SemanticKITTI `color_map` (semantic-kitti.yaml, BGR); moving-* ids share their static
// class's colour. Unlabeled (0) and ids outside the table: grey (110, 110, 110), so they stay
// visible on the dark backgrounds of the pictures (the devkit draws 0 black).
cv::Vec3b classColour(uint16_t semantic_id);
// A bright colour per track id (hue stepped by the golden ratio, so neighbouring ids differ);
// id -1 (untracked): white.
cv::Vec3b trackColour(int track_id);

inline cv::Scalar toScalar(const cv::Vec3b& c) {
  return {double(c[0]), double(c[1]), double(c[2])};
}

// Text in FONT_HERSHEY_SIMPLEX, anti-aliased; origin = the left end of the baseline.
void drawText(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
              const cv::Scalar& colour, int thickness = 1);
// Width and height (ascent) of drawText's text in pixels.
cv::Size textSize(const std::string& text, double scale, int thickness = 1);

struct LegendEntry {
  std::string name;
  cv::Scalar colour;
  bool line = false;  // a line sample instead of a filled square
};
// Entries one per row from top_left downwards (row_px apart); returns the y below the last row.
int drawLegendColumn(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point top_left,
                     const cv::Scalar& text_colour, int row_px = 22, double text_scale = 0.5);
// Entries left to right, wrapping at max_x; returns the y below the last row.
int drawLegendRows(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point top_left,
                   int max_x, const cv::Scalar& text_colour, int row_px = 22,
                   double text_scale = 0.5);
// One legend entry per colour of the classes present in labels, in ascending id order; a
// moving-* id shares its static class's entry ("car / moving-car"). Classes with fewer than
// min_share of the points are left out.
std::vector<LegendEntry> classLegend(std::span<const uint16_t> labels, double min_share = 0);

// A top-down view of the x-y plane: x to the right, y up. A point (x, y) lands in pixel
// (floor(u), floor(v)) with u = (x - x_min) / metres_per_pixel, v = (y_max - y) /
// metres_per_pixel.
struct BevView {
  double x_min = 0;  // m, world x of the left image edge
  double y_max = 0;  // m, world y of the top image edge
  double metres_per_pixel = 0.2;
  int width_px = 0;
  int height_px = 0;

  cv::Point2d toPixel(double x, double y) const {
    return {(x - x_min) / metres_per_pixel, (y_max - y) / metres_per_pixel};
  }
  // The area [lo, hi] grown by margin_m on every side, scaled so that its longer side is
  // max_side_px pixels; the shorter side is at least min_side_px (the area is centred in it).
  static BevView fit(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double margin_m,
                     int max_side_px, int min_side_px);
};

// Top-most point per pixel (z-buffer on z): each point is drawn as a square of 2 r + 1 pixels
// in the colour of its semantic label; points outside the image are skipped.
void splatTopDown(cv::Mat& image, const BevView& view, std::span<const Eigen::Vector3f> points,
                  std::span<const uint16_t> labels, int radius_px);
// A metric scale bar (1, 2 or 5 times a power of ten, about a fifth of the width) with its
// length written above it; bottom_left is the left end of the bar.
void drawScaleBar(cv::Mat& image, const BevView& view, cv::Point bottom_left,
                  const cv::Scalar& colour);

}  // namespace unilips::report
