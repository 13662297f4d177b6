#include "unilips/report/scan_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "unilips/core/labels.hpp"

namespace unilips::report {
namespace {

std::vector<uint16_t> semantics(std::span<const uint32_t> words) {
  std::vector<uint16_t> out(words.size());
  for (std::size_t i = 0; i < words.size(); ++i) out[i] = core::semanticOf(words[i]);
  return out;
}

// The ego vehicle at the panel centre: a white outline of a 4.5 x 1.8 m car facing +x.
void drawEgo(cv::Mat& panel, const BevView& view) {
  std::vector<cv::Point> px;
  for (const auto& [x, y] : {std::pair{2.25, 0.9}, {2.25, -0.9}, {-2.25, -0.9}, {-2.25, 0.9}}) {
    const cv::Point2d p = view.toPixel(x, y);
    px.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  }
  cv::polylines(panel, px, true, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

void drawPanel(cv::Mat& panel, const BevView& view, std::span<const Eigen::Vector3f> points,
               const std::vector<uint16_t>& labels, const ScanViewSettings& s) {
  splatTopDown(panel, view, points, labels, s.point_radius_px);
  drawEgo(panel, view);
  drawScaleBar(panel, view, {16, panel.rows - 16}, s.text_colour);
}

}  // namespace

ScanView renderScanView(std::span<const Eigen::Vector3f> points,
                        std::span<const uint32_t> predicted,
                        std::optional<std::span<const uint32_t>> truth, const ScanViewSettings& s) {
  if (predicted.size() != points.size() || (truth && truth->size() != points.size()))
    throw std::invalid_argument("renderScanView: " + std::to_string(points.size()) +
                                " points but " + std::to_string(predicted.size()) +
                                " predicted / " + std::to_string(truth ? truth->size() : 0) +
                                " ground-truth labels");
  ScanView out;
  const int n = std::max(16, s.panel_px);
  out.view.metres_per_pixel = 2.0 * s.range_m / n;
  out.view.x_min = -s.range_m;
  out.view.y_max = s.range_m;
  out.view.width_px = out.view.height_px = n;

  const std::vector<uint16_t> pred = semantics(predicted);
  std::vector<uint16_t> gt;
  if (truth) gt = semantics(*truth);
  std::vector<uint16_t> all = pred;
  all.insert(all.end(), gt.begin(), gt.end());
  const std::vector<LegendEntry> legend = classLegend(all, 1e-4);

  const int width = truth ? 2 * n + s.gap_px : n;
  // Legend height: lay it out once on a scratch image to count its rows.
  cv::Mat scratch(1, 1, CV_8UC3);
  const int legend_h =
      drawLegendRows(scratch, legend, {12, 0}, width - 12, s.text_colour) + (truth ? 34 : 10);
  out.image = cv::Mat(s.title_px + n + legend_h, width, CV_8UC3, s.background);

  out.left = cv::Rect(0, s.title_px, n, n);
  cv::Mat left = out.image(out.left);
  drawPanel(left, out.view, points, pred, s);
  out.agreement_pct = out.agreement_predicted_pct = std::numeric_limits<double>::quiet_NaN();
  if (truth) {
    out.right = cv::Rect(n + s.gap_px, s.title_px, n, n);
    cv::Mat right = out.image(out.right);
    drawPanel(right, out.view, points, gt, s);
    std::size_t labelled = 0, both = 0, agree = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      if (gt[i] == core::label::kUnlabeled) continue;
      ++labelled;
      both += pred[i] != core::label::kUnlabeled;
      agree += pred[i] == gt[i];
    }
    if (labelled) out.agreement_pct = 100.0 * static_cast<double>(agree) / labelled;
    if (both) out.agreement_predicted_pct = 100.0 * static_cast<double>(agree) / both;
    cv::rectangle(out.image, cv::Rect(n, 0, s.gap_px, s.title_px + n), cv::Scalar(70, 70, 70),
                  cv::FILLED);
  }

  const int base = s.title_px - 14;
  drawText(out.image, s.left_title, {12, base}, 0.75, s.text_colour, 2);
  if (truth) {
    drawText(out.image, s.right_title, {out.right.x + 12, base}, 0.75, s.text_colour, 2);
    if (std::isfinite(out.agreement_pct)) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "same label: %.1f %% of labelled points, %.1f %% of those unilips labelled",
                    out.agreement_pct, out.agreement_predicted_pct);
      drawText(out.image, text, {12, out.image.rows - 14}, 0.5, s.text_colour);
    }
  } else {
    const std::string note = "no ground truth in this log";
    drawText(out.image, note, {n - textSize(note, 0.5).width - 12, base}, 0.5, s.text_colour);
  }
  drawLegendRows(out.image, legend, {12, s.title_px + n + 6}, width - 12, s.text_colour);
  return out;
}

}  // namespace unilips::report
