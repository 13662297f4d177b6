#include "unilips/report/depth_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "unilips/report/draw.hpp"

namespace unilips::report {
namespace {

static_assert(cv::COLORMAP_TURBO == 20, "DepthViewSettings::colormap documents 20 as TURBO");

// Metres as CV_32FC1, 0 = none.
cv::Mat toMetres(const cv::Mat& depth) {
  cv::Mat m;
  if (depth.type() == CV_16UC1) {
    depth.convertTo(m, CV_32F, 1.0 / 256.0);
  } else if (depth.type() == CV_32FC1) {
    m = depth.clone();
    m.forEach<float>([](float& v, const int*) {
      if (!(std::isfinite(v) && v > 0)) v = 0;
    });
  } else {
    throw std::invalid_argument("renderDepthView: depth images must be CV_16UC1 or CV_32FC1");
  }
  return m;
}

// Empty pixels take the nearest depth within r pixels.
cv::Mat dilateNearest(const cv::Mat& m, int r) {
  if (r <= 0) return m;
  cv::Mat inf = m.clone();
  inf.setTo(std::numeric_limits<float>::infinity(), m <= 0);
  cv::Mat nearest;
  cv::erode(inf, nearest, cv::getStructuringElement(cv::MORPH_RECT, {2 * r + 1, 2 * r + 1}));
  cv::Mat out = m.clone();
  const cv::Mat fill = (m <= 0) & (nearest < std::numeric_limits<float>::infinity());
  nearest.copyTo(out, fill);
  return out;
}

uint8_t scaleIndex(double depth_m, const DepthViewSettings& s) {
  const double t = std::clamp(depth_m / std::max(1e-6, s.max_depth_m), 0.0, 1.0);
  const int i = static_cast<int>(std::lround(255.0 * t));
  return static_cast<uint8_t>(s.near_is_warm ? 255 - i : i);
}

void drawPanel(cv::Mat& panel, const cv::Mat& metres, const cv::Mat& camera,
               const DepthViewSettings& s) {
  if (!camera.empty()) {
    camera.convertTo(panel, CV_8UC3, s.image_brightness);
  }
  if (metres.empty()) {
    const std::string note = "not available";
    const cv::Size ts = textSize(note, 0.8, 2);
    drawText(panel, note, {(panel.cols - ts.width) / 2, (panel.rows + ts.height) / 2}, 0.8,
             s.text_colour, 2);
    return;
  }
  cv::Mat index(metres.size(), CV_8UC1);
  for (int y = 0; y < metres.rows; ++y)
    for (int x = 0; x < metres.cols; ++x)
      index.at<uint8_t>(y, x) = scaleIndex(metres.at<float>(y, x), s);
  cv::Mat colour;
  cv::applyColorMap(index, colour, s.colormap);
  colour.copyTo(panel, metres > 0);
}

std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100.0 * share);
  return text;
}

}  // namespace

cv::Vec3b depthColour(double depth_m, const DepthViewSettings& s) {
  cv::Mat index(1, 1, CV_8UC1, cv::Scalar(scaleIndex(depth_m, s))), colour;
  cv::applyColorMap(index, colour, s.colormap);
  return colour.at<cv::Vec3b>(0, 0);
}

double depthCoverage(const cv::Mat& depth) {
  if (depth.empty()) return 0;
  return static_cast<double>(cv::countNonZero(toMetres(depth) > 0)) /
         static_cast<double>(depth.total());
}

DepthView renderDepthView(const cv::Mat& dense, const cv::Mat& raw, const cv::Mat& camera,
                          const DepthViewSettings& s) {
  if (dense.empty() && raw.empty())
    throw std::invalid_argument("renderDepthView: neither a dense nor a raw depth image");
  const cv::Size size = dense.empty() ? raw.size() : dense.size();
  if ((!dense.empty() && dense.size() != size) || (!raw.empty() && raw.size() != size) ||
      (!camera.empty() && camera.size() != size))
    throw std::invalid_argument("renderDepthView: the images differ in size");
  if (!camera.empty() && camera.type() != CV_8UC3)
    throw std::invalid_argument("renderDepthView: the camera image must be CV_8UC3");
  const cv::Mat dense_m = dense.empty() ? cv::Mat() : dilateNearest(toMetres(dense), s.dilate_px);
  const cv::Mat raw_m = raw.empty() ? cv::Mat() : dilateNearest(toMetres(raw), s.dilate_px);

  const int w = size.width, h = size.height, bar_area = s.bar_height_px + 44;
  DepthView out;
  out.image = cv::Mat(2 * (s.title_px + h) + bar_area, w, CV_8UC3, s.background);
  out.top = cv::Rect(0, s.title_px, w, h);
  out.bottom = cv::Rect(0, 2 * s.title_px + h, w, h);
  cv::Mat top = out.image(out.top), bottom = out.image(out.bottom);
  drawPanel(top, dense_m, camera, s);
  drawPanel(bottom, raw_m, camera, s);
  const auto title = [&](const std::string& text, const cv::Mat& depth, int panel_y) {
    std::string t = text;
    if (!depth.empty()) t += "   pixels with depth: " + percent(depthCoverage(depth));
    drawText(out.image, t, {10, panel_y - 10}, 0.6, s.text_colour);
  };
  title(s.top_title, dense, out.top.y);
  title(s.bottom_title, raw, out.bottom.y);

  // The colour bar: x = 0..width-1 spans 0..max_depth_m.
  const int bar_w = std::max(16, w - 2 * s.bar_margin_px);
  out.colour_bar = cv::Rect(s.bar_margin_px, out.bottom.y + h + 12, bar_w, s.bar_height_px);
  for (int x = 0; x < bar_w; ++x) {
    const double d = (x + 0.5) / bar_w * s.max_depth_m;
    const cv::Vec3b c = depthColour(d, s);
    out.image(cv::Rect(out.colour_bar.x + x, out.colour_bar.y, 1, s.bar_height_px))
        .setTo(toScalar(c));
  }
  const int ticks =
      s.tick_m > 0 ? static_cast<int>(std::floor(s.max_depth_m / s.tick_m + 1e-9)) : 0;
  for (int k = 0; k <= ticks; ++k) {
    const double d = k * s.tick_m;
    const int x = out.colour_bar.x + static_cast<int>(std::lround(d / s.max_depth_m * bar_w));
    const int y = out.colour_bar.y + s.bar_height_px;
    cv::line(out.image, {x, y}, {x, y + 5}, s.text_colour, 1);
    char text[32];
    std::snprintf(text, sizeof text, k == ticks ? "%g m" : "%g", d);
    const int tw = textSize(text, 0.45).width;
    drawText(out.image, text, {x - (k == ticks ? tw / 3 : tw / 2), y + 22}, 0.45, s.text_colour);
  }
  return out;
}

}  // namespace unilips::report
