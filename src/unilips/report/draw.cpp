#include "unilips/report/draw.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "unilips/core/labels.hpp"

namespace unilips::report {
namespace {

// semantic-kitti.yaml color_map (BGR).
constexpr std::array<std::pair<uint16_t, std::array<uint8_t, 3>>, 26> kPalette{{
    {1, {0, 0, 255}},      {10, {245, 150, 100}}, {11, {245, 230, 100}}, {13, {250, 80, 100}},
    {15, {150, 60, 30}},   {16, {255, 0, 0}},     {18, {180, 30, 80}},   {20, {255, 0, 0}},
    {30, {30, 30, 255}},   {31, {200, 40, 255}},  {32, {90, 30, 150}},   {40, {255, 0, 255}},
    {44, {255, 150, 255}}, {48, {75, 0, 75}},     {49, {75, 0, 175}},    {50, {0, 200, 255}},
    {51, {50, 120, 255}},  {52, {0, 150, 255}},   {60, {170, 255, 150}}, {70, {0, 175, 0}},
    {71, {0, 60, 135}},    {72, {80, 240, 150}},  {80, {150, 240, 255}}, {81, {0, 0, 255}},
    {99, {255, 255, 50}},  {251, {0, 0, 255}},
}};

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

}  // namespace

cv::Vec3b classColour(uint16_t semantic_id) {
  const uint16_t id = core::isMoving(semantic_id) && semantic_id != core::label::kMoving
                          ? core::toStatic(semantic_id)
                          : semantic_id;
  for (const auto& [k, c] : kPalette)
    if (k == id) return {c[0], c[1], c[2]};
  return {110, 110, 110};
}

cv::Vec3b trackColour(int track_id) {
  if (track_id < 0) return {255, 255, 255};
  const double golden = 0.6180339887498949;
  const double hue = std::fmod(0.11 + golden * track_id, 1.0);  // 0..1
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue * 180.0, 170, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

void drawText(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
              const cv::Scalar& colour, int thickness) {
  cv::putText(image, text, origin, kFont, scale, colour, thickness, cv::LINE_AA);
}

cv::Size textSize(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

namespace {

void drawEntry(cv::Mat& image, const LegendEntry& e, cv::Point at, int row_px,
               const cv::Scalar& text_colour, double text_scale) {
  const int box = std::max(8, row_px - 10);
  const int top = at.y + (row_px - box) / 2;
  if (e.line)
    cv::line(image, {at.x, top + box / 2}, {at.x + box, top + box / 2}, e.colour, 2, cv::LINE_AA);
  else
    cv::rectangle(image, cv::Rect(at.x, top, box, box), e.colour, cv::FILLED);
  const int text_h = textSize("Ag", text_scale).height;
  drawText(image, e.name, {at.x + box + 6, at.y + (row_px + text_h) / 2}, text_scale, text_colour);
}

int entryWidth(const LegendEntry& e, int row_px, double text_scale) {
  return std::max(8, row_px - 10) + 6 + textSize(e.name, text_scale).width + 16;
}

}  // namespace

int drawLegendColumn(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point top_left,
                     const cv::Scalar& text_colour, int row_px, double text_scale) {
  int y = top_left.y;
  for (const auto& e : entries) {
    drawEntry(image, e, {top_left.x, y}, row_px, text_colour, text_scale);
    y += row_px;
  }
  return y;
}

int drawLegendRows(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point top_left,
                   int max_x, const cv::Scalar& text_colour, int row_px, double text_scale) {
  int x = top_left.x, y = top_left.y;
  for (const auto& e : entries) {
    const int w = entryWidth(e, row_px, text_scale);
    if (x > top_left.x && x + w > max_x) {
      x = top_left.x;
      y += row_px;
    }
    drawEntry(image, e, {x, y}, row_px, text_colour, text_scale);
    x += w;
  }
  return entries.empty() ? y : y + row_px;
}

std::vector<LegendEntry> classLegend(std::span<const uint16_t> labels, double min_share) {
  std::map<uint16_t, std::size_t> counts;
  for (uint16_t l : labels) ++counts[l];
  // moving-* ids share their static class's colour: one entry "car / moving-car".
  std::map<uint16_t, std::string> names;  // by static id
  for (const auto& [id, n] : counts) {
    if (static_cast<double>(n) < min_share * static_cast<double>(labels.size())) continue;
    const uint16_t key = core::toStatic(id);
    std::string& name = names[key];
    name = name.empty()         ? std::string(core::labelName(id))
           : core::isMoving(id) ? name + " / " + std::string(core::labelName(id))
                                : std::string(core::labelName(id)) + " / " + name;
  }
  std::vector<LegendEntry> out;
  for (const auto& [id, name] : names) out.push_back({name, toScalar(classColour(id)), false});
  return out;
}

BevView BevView::fit(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double margin_m,
                     int max_side_px, int min_side_px) {
  const Eigen::Vector2d a = lo.cwiseMin(hi).array() - margin_m;
  const Eigen::Vector2d b = lo.cwiseMax(hi).array() + margin_m;
  const Eigen::Vector2d extent = (b - a).cwiseMax(Eigen::Vector2d(1e-3, 1e-3));
  BevView v;
  v.metres_per_pixel = extent.maxCoeff() / std::max(1, max_side_px);
  v.width_px = std::max(min_side_px, static_cast<int>(std::ceil(extent.x() / v.metres_per_pixel)));
  v.height_px = std::max(min_side_px, static_cast<int>(std::ceil(extent.y() / v.metres_per_pixel)));
  const Eigen::Vector2d centre = 0.5 * (a + b);
  v.x_min = centre.x() - 0.5 * v.width_px * v.metres_per_pixel;
  v.y_max = centre.y() + 0.5 * v.height_px * v.metres_per_pixel;
  return v;
}

void splatTopDown(cv::Mat& image, const BevView& view, std::span<const Eigen::Vector3f> points,
                  std::span<const uint16_t> labels, int radius_px) {
  const int w = image.cols, h = image.rows;
  std::vector<float> top(static_cast<std::size_t>(w) * h, -std::numeric_limits<float>::infinity());
  const double inv = 1.0 / view.metres_per_pixel;
  const std::size_t n = std::min(points.size(), labels.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = points[i];
    const double uf = (p.x() - view.x_min) * inv, vf = (view.y_max - p.y()) * inv;
    if (!(uf >= -radius_px && vf >= -radius_px && uf < w + radius_px && vf < h + radius_px))
      continue;  // also drops NaN
    const int u = static_cast<int>(std::floor(uf)), v = static_cast<int>(std::floor(vf));
    const cv::Vec3b colour = classColour(labels[i]);
    for (int y = std::max(0, v - radius_px); y <= std::min(h - 1, v + radius_px); ++y)
      for (int x = std::max(0, u - radius_px); x <= std::min(w - 1, u + radius_px); ++x) {
        float& z = top[static_cast<std::size_t>(y) * w + x];
        if (p.z() <= z) continue;
        z = p.z();
        image.at<cv::Vec3b>(y, x) = colour;
      }
  }
}

void drawScaleBar(cv::Mat& image, const BevView& view, cv::Point bottom_left,
                  const cv::Scalar& colour) {
  const double target_m = 0.2 * view.width_px * view.metres_per_pixel;
  const double p10 = std::pow(10.0, std::floor(std::log10(std::max(target_m, 1e-6))));
  double len_m = p10;
  for (double f : {1.0, 2.0, 5.0})
    if (f * p10 <= target_m) len_m = f * p10;
  const int len_px = static_cast<int>(std::lround(len_m / view.metres_per_pixel));
  const cv::Point a = bottom_left, b = bottom_left + cv::Point(len_px, 0);
  cv::line(image, a, b, colour, 3);
  cv::line(image, a, a - cv::Point(0, 8), colour, 2);
  cv::line(image, b, b - cv::Point(0, 8), colour, 2);
  char text[32];
  std::snprintf(text, sizeof text, "%g m", len_m);
  const cv::Size ts = textSize(text, 0.55);
  drawText(image, text, {a.x + (len_px - ts.width) / 2, a.y - 12}, 0.55, colour);
}

}  // namespace unilips::report
