#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "unilips/outputs/densify/depth_map.hpp"

namespace {

using unilips::core::Camera;
using unilips::densify::projectDepth;

// 64 x 48 pinhole, f = 50 px, principal point (32, 24); LiDAR x forward, y left, z up maps to
// camera x right, y down, z forward, the camera
// 0.27 m behind the LiDAR.
Camera camera(double p23 = 0.0) {
  Camera c;
  c.name = "test";
  c.width = 64;
  c.height = 48;
  c.P << 50, 0, 32, 0, 0, 50, 24, 0, 0, 0, 1, p23;
  Eigen::Matrix3d R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.T_cam_lidar = Eigen::Isometry3d::Identity();
  c.T_cam_lidar.linear() = R;
  c.T_cam_lidar.translation() = Eigen::Vector3d(0.0, -0.08, 0.27);  // camera z = LiDAR x + 0.27
  return c;
}

// LiDAR point whose camera-frame position is (X, Y, Z).
Eigen::Vector3f fromCamera(const Camera& c, double X, double Y, double Z) {
  return (c.T_cam_lidar.inverse() * Eigen::Vector3d(X, Y, Z)).cast<float>();
}

TEST(DepthMap, FrontoParallelPlaneFillsEveryPixelWithItsDepth) {
  const Camera c = camera();
  // LiDAR plane x = 12 m, i.e. camera z = 12.27 m; pixels are 0.245 m there, samples 5 cm.
  std::vector<Eigen::Vector3f> plane;
  for (int i = -200; i <= 200; ++i)
    for (int j = -150; j <= 150; ++j) plane.emplace_back(12.f, 0.05f * i, 0.05f * j);
  const cv::Mat d = projectDepth(plane, c);
  ASSERT_EQ(d.type(), CV_32FC1);
  ASSERT_EQ(d.rows, 48);
  ASSERT_EQ(d.cols, 64);
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u) EXPECT_NEAR(d.at<float>(v, u), 12.27f, 1e-5) << u << "," << v;
}

TEST(DepthMap, DepthIsTheThirdProjectedCoordinateIncludingP23) {
  // KITTI convention: depth = (P * p_cam).z, so a P(2,3) offset shifts it.
  const Camera c = camera(0.005);
  const cv::Mat d = projectDepth({fromCamera(c, 0.0, 0.0, 10.0)}, c);
  // The offset also shifts u and v: 32 * 10 / 10.005 = 31.98 -> column 31, row 23.
  EXPECT_NEAR(d.at<float>(23, 31), 10.005f, 1e-5);
  EXPECT_EQ(cv::countNonZero(d), 1);
}

TEST(DepthMap, PointLandsInTheFloorOfItsPixelCoordinates) {
  const Camera c = camera();
  // u = 50 * X / Z + 32 = 10.9, v = 50 * Y / Z + 24 = 3.2 at Z = 10 m.
  const cv::Mat d = projectDepth({fromCamera(c, (10.9 - 32) / 5.0, (3.2 - 24) / 5.0, 10.0)}, c);
  EXPECT_NEAR(d.at<float>(3, 10), 10.f, 1e-5);
  EXPECT_EQ(cv::countNonZero(d), 1);
}

TEST(DepthMap, NearestPointWinsInEitherOrder) {
  const Camera c = camera();
  const Eigen::Vector3f near = fromCamera(c, 0.5, 0.5, 10.0);  // u = v = 2.5 px off centre
  const Eigen::Vector3f far = fromCamera(c, 1.0, 1.0, 20.0);   // same pixel, twice as far
  for (const auto& pts : {std::vector<Eigen::Vector3f>{near, far}, {far, near}}) {
    const cv::Mat d = projectDepth(pts, c);
    EXPECT_NEAR(d.at<float>(26, 34), 10.f, 1e-5);
    EXPECT_EQ(cv::countNonZero(d), 1);
  }
}

TEST(DepthMap, PointsBehindTheCameraOrOutsideTheImageAreIgnored) {
  const Camera c = camera();
  const std::vector<Eigen::Vector3f> pts = {
      fromCamera(c, 0.0, 0.0, -5.0),   // behind: would land on the principal point
      fromCamera(c, 0.0, 0.0, 0.05),   // in front but nearer than min_depth_m (0.1 m)
      fromCamera(c, 10.0, 0.0, 10.0),  // u = 82 > 64
      fromCamera(c, 0.0, -6.0, 10.0),  // v = -6 < 0
      fromCamera(c, 6.4, 0.0, 10.0)};  // u = 64: just past the last column
  EXPECT_EQ(cv::countNonZero(projectDepth(pts, c)), 0);
  Camera unsized = c;
  unsized.width = 0;
  EXPECT_THROW(projectDepth(pts, unsized), std::invalid_argument);
}

// The documented projection computed plainly in double precision, one point at a time.
cv::Mat plainDepth(const std::vector<Eigen::Vector3f>& points, const Camera& c, double min_depth) {
  cv::Mat d = cv::Mat::zeros(c.height, c.width, CV_32F);
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3d h = c.P * (c.T_cam_lidar * p.cast<double>()).homogeneous();
    if (!(h.z() > min_depth) || !std::isfinite(h.z())) continue;
    const double u = h.x() / h.z(), v = h.y() / h.z();
    if (!(u >= 0 && v >= 0 && u < c.width && v < c.height)) continue;
    float& px = d.at<float>(static_cast<int>(v), static_cast<int>(u));
    if (px == 0.f || static_cast<float>(h.z()) < px) px = static_cast<float>(h.z());
  }
  return d;
}

// The fast projection (a float pre-test before the double one) keeps exactly the points the
// plain projection keeps: points within a thousandth of a pixel of the image border, within
// 0.1 mm of min_depth_m, far and near, behind the camera, with P(2,3) set.
TEST(DepthMap, EqualsThePlainDoubleProjectionAtTheBordersAndNearMinDepth) {
  const Camera c = camera(0.005);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Vector3f> pts;
  const double edges_u[] = {0.0, 64.0}, edges_v[] = {0.0, 48.0};
  for (int k = 0; k < 20000; ++k) {
    const double Z = k % 7 == 0   ? 0.1 + (uniform(rng) - 0.5) * 2e-4  // around min_depth
                     : k % 5 == 0 ? -5.0 * uniform(rng)                // behind
                                  : 0.2 + 240.0 * uniform(rng) * uniform(rng);
    double u = -4.0 + 72.0 * uniform(rng), v = -4.0 + 56.0 * uniform(rng);
    if (k % 3 == 0) u = edges_u[k % 2] + (uniform(rng) - 0.5) * 2e-3;
    if (k % 4 == 0) v = edges_v[k % 2] + (uniform(rng) - 0.5) * 2e-3;
    pts.push_back(fromCamera(c, (u - 32.0) * Z / 50.0, (v - 24.0) * Z / 50.0, Z));
  }
  for (const double min_depth : {0.1, 0.0, 3.0}) {
    const cv::Mat got = projectDepth(pts, c, min_depth), want = plainDepth(pts, c, min_depth);
    EXPECT_GT(cv::countNonZero(want), 1000) << min_depth;
    EXPECT_EQ(cv::countNonZero(got != want), 0) << min_depth;
  }
}

}  // namespace

namespace unilips::densify {
namespace {

// A far wall with a sparse near foreground: background pixels within the window of a nearer
// pixel are cleared, those farther away and the foreground stay.
TEST(DepthMapCulling, WindowClearsBackgroundBetweenSparseForegroundPixels) {
  cv::Mat depth(20, 30, CV_32FC1, cv::Scalar(50.0f));
  depth.at<float>(10, 10) = 10.0f;  // a sparse foreground pixel
  depth.at<float>(10, 14) = 10.0f;
  depth.at<float>(3, 25) = 49.5f;  // background noise within the tolerance: stays
  const std::size_t cleared = cullDepthImage(depth, 2, 1.0, 0.05);
  // The background in the union of the 5x5 windows of the two foreground pixels: 5 x 9 - 2.
  EXPECT_EQ(cleared, 43u);
  EXPECT_EQ(depth.at<float>(10, 10), 10.0f);
  EXPECT_EQ(depth.at<float>(10, 12), 0.0f);  // between the two: cleared
  EXPECT_EQ(depth.at<float>(8, 8), 0.0f);    // window corner
  EXPECT_EQ(depth.at<float>(7, 10), 50.0f);  // just outside the window
  EXPECT_EQ(depth.at<float>(10, 17), 50.0f);
  EXPECT_EQ(depth.at<float>(3, 26), 50.0f);  // 50 <= 49.5 + 1 + 0.05 * 50: kept
  cv::Mat off = depth.clone();
  EXPECT_EQ(cullDepthImage(off, 0, 1.0, 0.05), 0u);
  cv::Mat wrong(2, 2, CV_16UC1);
  EXPECT_THROW(cullDepthImage(wrong, 1, 1.0, 0.05), std::invalid_argument);
}

// A 10 x 10 px foreground square at 10 m on a full 50 m background: the edge rule clears the
// foreground pixels within 2 px of the background (the outer two rings), the window rule the
// background pixels within 2 px of the foreground; each reads the image as given.
TEST(DepthMapCulling, EdgeRuleClearsTheForegroundBorder) {
  cv::Mat background(30, 30, CV_32FC1, cv::Scalar(50.0f));
  background(cv::Rect(10, 10, 10, 10)).setTo(10.0f);
  cv::Mat edge_only = background.clone();
  EXPECT_EQ(cullDepthImage(edge_only, 0, 1.0, 0.05, 2), 100u - 36u);
  EXPECT_EQ(edge_only.at<float>(11, 11), 0.0f);   // second ring: cleared
  EXPECT_EQ(edge_only.at<float>(12, 12), 10.0f);  // inner 6 x 6: kept
  EXPECT_EQ(edge_only.at<float>(17, 17), 10.0f);
  EXPECT_EQ(edge_only.at<float>(9, 9), 50.0f);  // the background is not a border
  EXPECT_EQ(cv::countNonZero(edge_only), 900 - 64);
  cv::Mat both = background.clone();
  // Window rule: the 14 x 14 square around the foreground less the foreground itself.
  EXPECT_EQ(cullDepthImage(both, 2, 1.0, 0.05, 2), (100u - 36u) + (196u - 100u));
  EXPECT_EQ(both.at<float>(8, 8), 0.0f);
  EXPECT_EQ(both.at<float>(7, 7), 50.0f);
  EXPECT_EQ(both.at<float>(14, 14), 10.0f);
  // Within the tolerance (1 m + 5 %) nothing is an edge.
  cv::Mat gentle(30, 30, CV_32FC1, cv::Scalar(11.0f));
  gentle(cv::Rect(10, 10, 10, 10)).setTo(10.0f);
  EXPECT_EQ(cullDepthImage(gentle, 2, 1.0, 0.05, 2), 0u);
}

}  // namespace
}  // namespace unilips::densify
