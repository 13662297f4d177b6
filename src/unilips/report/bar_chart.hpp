#pragma once
// Per-class IoU as horizontal bars: one row per class (name, bar in the class colour, value),
// "n/a" for classes without a value, a dashed line at the mean of the values, and optionally a
// tick per class at a reference value (e.g. the IoU before propagation).
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace unilips::report {

struct BarItem {
  std::string name;
  double value_pct = std::numeric_limits<double>::quiet_NaN();      // NaN: "n/a"
  double reference_pct = std::numeric_limits<double>::quiet_NaN();  // NaN: no tick
  cv::Scalar colour{128, 128, 128};
};

struct BarChartSettings {
  std::string title = "per-class IoU";
  std::string reference_name = "";  // legend text of the reference ticks ("" = no legend)
  int name_px = 170;                // column of the class names (right-aligned)
  int bar_px = 520;                 // length of a 100 % bar
  int value_px = 90;                // column of the value labels right of the bars
  int row_px = 26;
  int bar_thickness_px = 18;
  int title_px = 48;
  int footer_px = 60;  // the axis labels and the legend
  cv::Scalar background{255, 255, 255};
  cv::Scalar text_colour{30, 30, 30};
  cv::Scalar grid_colour{225, 225, 225};
  cv::Scalar mean_colour{40, 40, 220};
  cv::Scalar reference_colour{20, 20, 20};
};

struct BarChart {
  cv::Mat image;                                               // CV_8UC3
  int bar_x0 = 0;                                              // column of 0 %
  double px_per_pct = 0;                                       // bar length per percent
  std::vector<int> row_y;                                      // centre row of each item's bar
  double mean_pct = std::numeric_limits<double>::quiet_NaN();  // of the finite values
};

BarChart renderBarChart(const std::vector<BarItem>& items, const BarChartSettings& settings = {});

}  // namespace unilips::report
