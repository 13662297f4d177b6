#include "unilips/report/birds_eye.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace unilips::report {
namespace {

// Drawn under trails and boxes so that they stand out on the coloured map.
const cv::Scalar kUnderlay(0, 0, 0);

// The x-y bounds of the scene's trajectory; of its trails and boxes when it has none; of its
// points (0.5 / 99.5 percentiles, robust to stray far points) when it has none of these.
bool sceneBounds(const BirdsEyeScene& s, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
  lo = Eigen::Vector2d::Constant(1e300);
  hi = Eigen::Vector2d::Constant(-1e300);
  bool any = false;
  const auto add = [&](const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    any = true;
  };
  for (const auto& p : s.trajectory) add(p);
  if (any) return true;
  for (const auto& t : s.trails)
    for (const auto& p : t.xy) add(p);
  for (const auto& b : s.boxes) add(b.centre.head<2>());
  if (any || s.points.empty()) return any;
  std::vector<float> xs, ys;
  xs.reserve(s.points.size());
  ys.reserve(s.points.size());
  for (const auto& p : s.points)
    if (p.allFinite()) xs.push_back(p.x()), ys.push_back(p.y());
  if (xs.empty()) return false;
  const auto quantile = [](std::vector<float>& v, double q) {
    auto it = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), it, v.end());
    return static_cast<double>(*it);
  };
  lo = {quantile(xs, 0.005), quantile(ys, 0.005)};
  hi = {quantile(xs, 0.995), quantile(ys, 0.995)};
  return true;
}

std::vector<cv::Point> toPixels(const BevView& view, const std::vector<Eigen::Vector2d>& xy) {
  std::vector<cv::Point> out;
  out.reserve(xy.size());
  for (const auto& p : xy) {
    const cv::Point2d q = view.toPixel(p.x(), p.y());
    if (std::isfinite(q.x) && std::isfinite(q.y) && std::abs(q.x) < 1e6 && std::abs(q.y) < 1e6)
      out.emplace_back(static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y)));
  }
  return out;
}

void drawTrajectory(cv::Mat& map, const BevView& view, const std::vector<Eigen::Vector2d>& xy,
                    const BirdsEyeSettings& s) {
  const std::vector<cv::Point> px = toPixels(view, xy);
  if (px.empty()) return;
  cv::polylines(map, px, false, s.trajectory_colour, s.trajectory_thickness_px, cv::LINE_AA);
  cv::circle(map, px.front(), 5, s.trajectory_colour, cv::FILLED, cv::LINE_AA);
  // An arrow head at the end, along the last ~12 px of the path.
  for (std::size_t k = px.size() - 1; k-- > 0;) {
    if (cv::norm(px.back() - px[k]) < 12 && k > 0) continue;
    if (px.back() != px[k])
      cv::arrowedLine(map, px[k], px.back(), s.trajectory_colour, s.trajectory_thickness_px,
                      cv::LINE_AA, 0, 0.9);
    break;
  }
}

}  // namespace

std::vector<Eigen::Vector2d> boxCorners(const core::Box3& box) {
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const double l = 0.5 * box.size_lwh.x(), w = 0.5 * box.size_lwh.y();
  std::vector<Eigen::Vector2d> out;
  for (const auto& [a, b] : {std::pair{l, w}, {l, -w}, {-l, -w}, {-l, w}})
    out.push_back(box.centre.head<2>() + Eigen::Vector2d(c * a - s * b, s * a + c * b));
  return out;
}

BirdsEye renderBirdsEye(const BirdsEyeScene& scene, const BirdsEyeSettings& s) {
  BirdsEye out;
  if (s.view) {
    out.view = *s.view;
  } else {
    Eigen::Vector2d lo, hi;
    if (!sceneBounds(scene, lo, hi)) lo = hi = Eigen::Vector2d::Zero();
    out.view = BevView::fit(lo, hi, s.margin_m, s.max_side_px, s.min_side_px);
  }
  const BevView& view = out.view;
  const int legend_w = std::max(0, s.legend_width_px);
  const std::vector<LegendEntry> classes =
      legend_w > 0 ? classLegend(scene.labels, s.legend_min_share) : std::vector<LegendEntry>{};
  std::vector<LegendEntry> overlays;
  if (!scene.trajectory.empty()) overlays.push_back({"ego trajectory", s.trajectory_colour, true});
  if (!scene.boxes.empty() || !scene.trails.empty())
    overlays.push_back({"track: box + trail", toScalar(trackColour(3)), true});
  // A long legend makes the picture taller than the map (background below the map).
  const int legend_h = 42 + 22 * static_cast<int>(classes.size() + overlays.size()) + 12 + 16;
  out.image = cv::Mat(legend_w > 0 ? std::max(view.height_px, legend_h) : view.height_px,
                      view.width_px + legend_w, CV_8UC3, s.background);
  cv::Mat map = out.image(cv::Rect(0, 0, view.width_px, view.height_px));
  splatTopDown(map, view, scene.points, scene.labels, s.point_radius_px);

  drawTrajectory(map, view, scene.trajectory, s);
  for (const auto& t : scene.trails) {
    const std::vector<cv::Point> px = toPixels(view, t.xy);
    if (px.size() < 2) continue;
    cv::polylines(map, px, false, kUnderlay, s.trail_thickness_px + 2, cv::LINE_AA);
    cv::polylines(map, px, false, toScalar(trackColour(t.track_id)), s.trail_thickness_px,
                  cv::LINE_AA);
  }
  for (const auto& b : scene.boxes) {
    const cv::Scalar colour = toScalar(trackColour(b.track_id));
    const std::vector<cv::Point> px = toPixels(view, boxCorners(b));
    if (px.size() != 4) continue;
    cv::polylines(map, px, true, kUnderlay, s.box_thickness_px + 2, cv::LINE_AA);
    cv::polylines(map, px, true, colour, s.box_thickness_px, cv::LINE_AA);
    const cv::Point2d c = view.toPixel(b.centre.x(), b.centre.y());
    const cv::Point centre(static_cast<int>(std::floor(c.x)), static_cast<int>(std::floor(c.y)));
    cv::line(map, centre, (px[0] + px[1]) / 2, colour, 1, cv::LINE_AA);  // heading
  }
  if (s.scale_bar) drawScaleBar(map, view, {20, view.height_px - 20}, s.text_colour);

  if (legend_w > 0) {
    cv::Mat panel = out.image(cv::Rect(view.width_px, 0, legend_w, out.image.rows));
    panel -= cv::Scalar(8, 8, 8);  // a slightly darker panel
    int y = 16;
    drawText(panel, "classes", {14, y + 14}, 0.6, s.text_colour);
    y += 26;
    y = drawLegendColumn(panel, classes, {14, y}, s.text_colour);
    if (!overlays.empty()) drawLegendColumn(panel, overlays, {14, y + 12}, s.text_colour);
  }
  return out;
}

}  // namespace unilips::report
