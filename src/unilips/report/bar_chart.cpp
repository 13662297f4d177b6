#include "unilips/report/bar_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "unilips/report/draw.hpp"

namespace unilips::report {
namespace {

std::string pct(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

void dashedVertical(cv::Mat& image, int x, int y0, int y1, const cv::Scalar& colour) {
  for (int y = y0; y < y1; y += 9) cv::line(image, {x, y}, {x, std::min(y + 5, y1)}, colour, 2);
}

}  // namespace

BarChart renderBarChart(const std::vector<BarItem>& items, const BarChartSettings& s) {
  BarChart out;
  const int n = static_cast<int>(items.size());
  const int width = s.name_px + s.bar_px + s.value_px + 24;
  const int plot_top = s.title_px, plot_bottom = s.title_px + n * s.row_px;
  out.image = cv::Mat(plot_bottom + s.footer_px, width, CV_8UC3, s.background);
  out.bar_x0 = s.name_px + 12;
  out.px_per_pct = s.bar_px / 100.0;
  cv::Mat& img = out.image;

  // Grid every 20 %, labelled below the plot.
  for (int g = 0; g <= 100; g += 20) {
    const int x = out.bar_x0 + static_cast<int>(std::lround(g * out.px_per_pct));
    cv::line(img, {x, plot_top - 4}, {x, plot_bottom + 4}, s.grid_colour, 1);
    const std::string t = g == 100 ? "100 %" : std::to_string(g);
    drawText(img, t, {x - textSize(t, 0.42).width / 2, plot_bottom + 20}, 0.42, s.text_colour);
  }

  double sum = 0;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const BarItem& it = items[i];
    const int yc = plot_top + i * s.row_px + s.row_px / 2;
    out.row_y.push_back(yc);
    const int text_h = textSize("Ag", 0.5).height;
    const int name_w = textSize(it.name, 0.5).width;
    drawText(img, it.name, {s.name_px - name_w, yc + text_h / 2}, 0.5, s.text_colour);
    const bool has = std::isfinite(it.value_pct);
    int end = out.bar_x0;
    if (has) {
      const double v = std::clamp(it.value_pct, 0.0, 100.0);
      sum += it.value_pct;
      ++count;
      const int len = static_cast<int>(std::lround(v * out.px_per_pct));
      end = out.bar_x0 + len;
      if (len > 0) {
        const cv::Rect bar(out.bar_x0, yc - s.bar_thickness_px / 2, len, s.bar_thickness_px);
        img(bar).setTo(it.colour);
        // A thin darker edge so that pale class colours stand out on white.
        cv::rectangle(img, bar, it.colour * 0.6, 1);
      }
    }
    if (std::isfinite(it.reference_pct)) {
      const int x =
          out.bar_x0 +
          static_cast<int>(std::lround(std::clamp(it.reference_pct, 0.0, 100.0) * out.px_per_pct));
      cv::line(img, {x, yc - s.bar_thickness_px / 2 - 2}, {x, yc + s.bar_thickness_px / 2 + 2},
               s.reference_colour, 2);
    }
    const std::string label = has ? pct(it.value_pct) : "n/a";
    drawText(img, label, {end + 8, yc + text_h / 2}, 0.48,
             has ? s.text_colour : cv::Scalar(150, 150, 150));
  }

  char title[128];
  if (count > 0) {
    out.mean_pct = sum / count;
    const int x =
        out.bar_x0 +
        static_cast<int>(std::lround(std::clamp(out.mean_pct, 0.0, 100.0) * out.px_per_pct));
    dashedVertical(img, x, plot_top - 6, plot_bottom + 2, s.mean_colour);
    std::snprintf(title, sizeof title, "%s  (mean %.1f %% over %d classes)", s.title.c_str(),
                  out.mean_pct, count);
  } else {
    std::snprintf(title, sizeof title, "%s  (no values)", s.title.c_str());
  }
  drawText(img, title, {12, 30}, 0.65, s.text_colour, 1);

  // Legend of the mean line and the reference ticks, bottom right.
  int x = out.bar_x0;
  const int y = plot_bottom + 44;
  if (count > 0) {
    dashedVertical(img, x, y - 12, y + 2, s.mean_colour);
    drawText(img, "mean", {x + 8, y}, 0.42, s.text_colour);
    x += 70;
  }
  if (!s.reference_name.empty()) {
    cv::line(img, {x, y - 12}, {x, y + 2}, s.reference_colour, 2);
    drawText(img, s.reference_name, {x + 8, y}, 0.42, s.text_colour);
  }
  return out;
}

}  // namespace unilips::report
