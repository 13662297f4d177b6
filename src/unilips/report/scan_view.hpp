#pragma once
// One LiDAR scan seen from above, coloured by label: the predicted labels ("unilips", left) next
// to the ground truth (right) in the same view, a legend of the classes present below, and the
// share of labelled points on which the two agree. Without ground truth: the prediction alone,
// with a note.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string>

#include "unilips/report/draw.hpp"

namespace unilips::report {

struct ScanViewSettings {
  int panel_px = 760;       // each panel is square
  double range_m = 45;      // half the side of a panel, m (the sensor at the panel centre)
  int point_radius_px = 1;  // each point drawn as a (2 r + 1)^2 square, top-most wins
  int title_px = 44;        // title bar above the panels
  int gap_px = 8;           // between the panels
  cv::Scalar background{28, 28, 28};
  cv::Scalar text_colour{235, 235, 235};
  std::string left_title = "unilips";
  std::string right_title = "ground truth";
};

struct ScanView {
  cv::Mat image;   // CV_8UC3
  BevView view;    // pixel mapping inside each panel (sensor frame)
  cv::Rect left;   // the prediction panel
  cv::Rect right;  // the ground-truth panel; empty without ground truth
  // Ground-truth-labelled points whose predicted semantic id matches (NaN: none or no truth),
  // and the same among the points unilips labelled too.
  double agreement_pct = 0;
  double agreement_predicted_pct = 0;
};

// points: sensor frame, m; predicted and truth: SemanticKITTI label words (semantic id in the
// lower 16 bits), one per point (truth may be absent). Throws std::invalid_argument when a label
// vector's length differs from points'.
ScanView renderScanView(std::span<const Eigen::Vector3f> points,
                        std::span<const uint32_t> predicted,
                        std::optional<std::span<const uint32_t>> truth,
                        const ScanViewSettings& settings = {});

}  // namespace unilips::report
