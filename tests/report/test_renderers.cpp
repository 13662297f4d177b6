// The report's renderers on synthetic inputs: points, boxes, labels, depths and IoU values at
// known places must show up in the expected colours at the expected pixels.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "unilips/core/labels.hpp"
#include "unilips/report/bar_chart.hpp"
#include "unilips/report/birds_eye.hpp"
#include "unilips/report/depth_view.hpp"
#include "unilips/report/scan_view.hpp"

using namespace unilips;
using namespace unilips::report;

namespace {

int colourDistance(const cv::Vec3b& a, const cv::Vec3b& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}
cv::Vec3b toVec(const cv::Scalar& s) {
  return {static_cast<uint8_t>(s[0]), static_cast<uint8_t>(s[1]), static_cast<uint8_t>(s[2])};
}
// Smallest colour distance to c within r pixels of (x, y).
int nearestColour(const cv::Mat& image, cv::Point p, const cv::Vec3b& c, int r = 1) {
  int best = 1 << 30;
  for (int y = p.y - r; y <= p.y + r; ++y)
    for (int x = p.x - r; x <= p.x + r; ++x)
      if (x >= 0 && y >= 0 && x < image.cols && y < image.rows)
        best = std::min(best, colourDistance(image.at<cv::Vec3b>(y, x), c));
  return best;
}
cv::Point floorPixel(const cv::Point2d& p) {
  return {static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y))};
}

BevView testView() {
  BevView v;
  v.x_min = 0;
  v.y_max = 10;
  v.metres_per_pixel = 0.1;
  v.width_px = 400;
  v.height_px = 200;
  return v;
}

}  // namespace

TEST(BirdsEye, CarPointInTheCarColourAtItsPixelTopMostWins) {
  // A car point above a road point in the same place, and a road point alone further left.
  const std::vector<Eigen::Vector3f> pts{
      {12.34f, -4.56f, 0.2f}, {12.34f, -4.56f, 1.5f}, {5.0f, 2.0f, 0.0f}};
  const std::vector<uint16_t> labels{core::label::kRoad, core::label::kCar, core::label::kRoad};
  BirdsEyeSettings s;
  s.view = testView();
  s.scale_bar = false;
  const BirdsEye bev = renderBirdsEye({pts, labels, {}, {}, {}}, s);
  ASSERT_EQ(bev.image.type(), CV_8UC3);
  EXPECT_EQ(bev.image.cols, 400 + s.legend_width_px);
  EXPECT_EQ(bev.image.rows, 200);
  // u = 12.34 / 0.1 = 123.4, v = (10 + 4.56) / 0.1 = 145.6.
  EXPECT_EQ(bev.image.at<cv::Vec3b>(145, 123), classColour(core::label::kCar));
  EXPECT_EQ(classColour(core::label::kCar), cv::Vec3b(245, 150, 100));  // the devkit's BGR
  EXPECT_EQ(bev.image.at<cv::Vec3b>(80, 50), classColour(core::label::kRoad));
  EXPECT_EQ(bev.image.at<cv::Vec3b>(145, 126), toVec(s.background));
  EXPECT_EQ(bev.image.at<cv::Vec3b>(147, 123), toVec(s.background));
}

TEST(BirdsEye, BoxCornersLandOnTheExpectedPixels) {
  core::Box3 box;
  box.centre = {20, 0, 1};
  box.size_lwh = {4, 2, 1.5};
  box.yaw = M_PI / 6;
  box.track_id = 7;
  const auto corners = boxCorners(box);
  ASSERT_EQ(corners.size(), 4u);
  const Eigen::Vector2d front_left =
      box.centre.head<2>() + Eigen::Rotation2Dd(box.yaw) * Eigen::Vector2d(2, 1);
  EXPECT_LT((corners[0] - front_left).norm(), 1e-12);
  BirdsEyeSettings s;
  s.view = testView();
  s.scale_bar = false;
  s.legend_width_px = 0;
  const BirdsEye bev = renderBirdsEye({{}, {}, {}, {box}, {}}, s);
  const cv::Vec3b colour = trackColour(7);
  EXPECT_NE(colour, trackColour(8));
  for (const auto& c : corners) {
    const cv::Point px = floorPixel(bev.view.toPixel(c.x(), c.y()));
    EXPECT_LE(nearestColour(bev.image, px, colour), 30) << px;
  }
  // Inside the box, behind the centre (no heading line there): the background.
  const Eigen::Vector2d rear =
      box.centre.head<2>() + Eigen::Rotation2Dd(box.yaw) * Eigen::Vector2d(-1, 0);
  const cv::Point px = floorPixel(bev.view.toPixel(rear.x(), rear.y()));
  EXPECT_EQ(bev.image.at<cv::Vec3b>(px), toVec(s.background));
}

TEST(BirdsEye, FittedViewHoldsTheWholeTrajectory) {
  BirdsEyeScene scene;
  scene.trajectory = {{-30, 5}, {0, 0}, {150, 40}};
  BirdsEyeSettings s;
  const BirdsEye bev = renderBirdsEye(scene, s);
  EXPECT_EQ(std::max(bev.view.width_px, bev.view.height_px), s.max_side_px);
  for (const auto& p : scene.trajectory) {
    const cv::Point2d q = bev.view.toPixel(p.x(), p.y());
    EXPECT_GE(q.x, s.margin_m / bev.view.metres_per_pixel - 1);
    EXPECT_LE(q.x, bev.view.width_px - s.margin_m / bev.view.metres_per_pixel + 1);
    EXPECT_GT(q.y, 0);
    EXPECT_LT(q.y, bev.view.height_px);
  }
}

TEST(ScanView, PredictionLeftGroundTruthRightAtTheSamePixel) {
  const std::vector<Eigen::Vector3f> pts{{10, 5, 0}, {-20, -8, 0}, {30, 30, 0}};
  const std::vector<uint32_t> pred{core::makeLabel(core::label::kCar, 3), core::label::kRoad, 0};
  const std::vector<uint32_t> gt{core::label::kRoad, core::label::kRoad, core::label::kBuilding};
  ScanViewSettings s;
  const ScanView v = renderScanView(pts, pred, std::span<const uint32_t>(gt), s);
  ASSERT_FALSE(v.right.empty());
  EXPECT_EQ(v.left.size(), v.right.size());
  const auto at = [&](const cv::Rect& panel, const Eigen::Vector3f& p) {
    return v.image.at<cv::Vec3b>(floorPixel(v.view.toPixel(p.x(), p.y())) + panel.tl());
  };
  EXPECT_EQ(at(v.left, pts[0]), classColour(core::label::kCar));
  EXPECT_EQ(at(v.right, pts[0]), classColour(core::label::kRoad));
  EXPECT_EQ(at(v.left, pts[1]), classColour(core::label::kRoad));
  EXPECT_EQ(at(v.left, pts[2]), cv::Vec3b(110, 110, 110));  // unlabeled: grey
  EXPECT_EQ(at(v.right, pts[2]), classColour(core::label::kBuilding));
  EXPECT_NEAR(v.agreement_pct, 100.0 / 3, 1e-9);
  EXPECT_NEAR(v.agreement_predicted_pct, 50.0, 1e-9);

  // Without ground truth: one panel, the prediction.
  const ScanView alone = renderScanView(pts, pred, std::nullopt, s);
  EXPECT_TRUE(alone.right.empty());
  EXPECT_EQ(alone.image.cols, s.panel_px);
  EXPECT_TRUE(std::isnan(alone.agreement_pct));
  EXPECT_THROW(renderScanView(pts, std::vector<uint32_t>(2), std::nullopt, s),
               std::invalid_argument);
}

TEST(DepthView, KnownDepthTakesTheColourBarColourAtItsPosition) {
  cv::Mat dense(100, 400, CV_16UC1, cv::Scalar(0));
  dense.at<uint16_t>(30, 200) = 20 * 256;  // 20 m in the KITTI depth format
  cv::Mat raw(100, 400, CV_32FC1, cv::Scalar(0));
  raw.at<float>(60, 100) = 60.0f;
  DepthViewSettings s;
  const DepthView v = renderDepthView(dense, raw, cv::Mat(), s);
  ASSERT_EQ(v.image.cols, 400);
  const auto barColourNear = [&](double depth_m, const cv::Vec3b& c) {
    const int x =
        v.colour_bar.x + static_cast<int>(std::floor(depth_m / s.max_depth_m * v.colour_bar.width));
    return nearestColour(v.image, {x, v.colour_bar.y + v.colour_bar.height / 2}, c, 1);
  };
  const cv::Vec3b c20 = v.image.at<cv::Vec3b>(cv::Point(200, 30) + v.top.tl());
  const cv::Vec3b c60 = v.image.at<cv::Vec3b>(cv::Point(100, 60) + v.bottom.tl());
  EXPECT_EQ(c20, depthColour(20, s));
  EXPECT_EQ(c60, depthColour(60, s));
  EXPECT_EQ(barColourNear(20, c20), 0);
  EXPECT_EQ(barColourNear(60, c60), 0);
  EXPECT_GT(colourDistance(c20, c60), 100);  // the scale tells 20 m from 60 m
  EXPECT_EQ(v.image.at<cv::Vec3b>(cv::Point(10, 10) + v.top.tl()), toVec(s.background));
  EXPECT_NEAR(depthCoverage(dense), 1.0 / 40000, 1e-12);

  // A camera image shows, darkened, where a map has no depth.
  const cv::Mat camera(100, 400, CV_8UC3, cv::Scalar(200, 100, 50));
  const DepthView over = renderDepthView(dense, cv::Mat(), camera, s);
  EXPECT_EQ(over.image.at<cv::Vec3b>(cv::Point(10, 10) + over.top.tl()), cv::Vec3b(60, 30, 15));
  EXPECT_EQ(over.image.at<cv::Vec3b>(cv::Point(200, 30) + over.top.tl()), c20);
  EXPECT_THROW(renderDepthView(cv::Mat(), cv::Mat(), cv::Mat(), s), std::invalid_argument);
  EXPECT_THROW(renderDepthView(dense, cv::Mat(50, 50, CV_16UC1), cv::Mat(), s),
               std::invalid_argument);
}

TEST(BarChart, BarLengthsAreProportionalToIoU) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BarItem> items{{"full", 100, nan, {200, 60, 60}},
                                   {"half", 50, 30, {60, 200, 60}},
                                   {"absent", nan, nan, {60, 60, 200}},
                                   {"quarter", 25, nan, {200, 200, 60}}};
  const BarChart chart = renderBarChart(items);
  ASSERT_EQ(chart.row_y.size(), 4u);
  // Bar length: the rightmost pixel of the bar's colour (or its darker edge) on its centre row.
  const auto length = [&](std::size_t i) {
    const cv::Vec3b fill = toVec(items[i].colour), edge = toVec(items[i].colour * 0.6);
    int last = chart.bar_x0 - 1;
    for (int x = chart.bar_x0; x < chart.image.cols; ++x) {
      const cv::Vec3b p = chart.image.at<cv::Vec3b>(chart.row_y[i], x);
      if (p == fill || p == edge) last = x;
    }
    return last - chart.bar_x0 + 1;
  };
  const int full = length(0), half = length(1), absent = length(2), quarter = length(3);
  EXPECT_NEAR(full, 100 * chart.px_per_pct, 2);
  EXPECT_NEAR(2.0 * half, full, 2);
  EXPECT_NEAR(4.0 * quarter, full, 4);
  EXPECT_EQ(absent, 0);
  EXPECT_NEAR(chart.mean_pct, 175.0 / 3, 1e-9);
  // The dashed mean line crosses the plot at the mean.
  const int mx = chart.bar_x0 + static_cast<int>(std::lround(chart.mean_pct * chart.px_per_pct));
  int hits = 0;
  for (int y = chart.row_y.front(); y <= chart.row_y.back(); ++y)
    hits += nearestColour(chart.image, {mx, y}, toVec(BarChartSettings{}.mean_colour), 1) == 0;
  EXPECT_GT(hits, 10);
}
