#include <gtest/gtest.h>

#include <random>

#include "unilips/image/lifting.hpp"

namespace unilips::image {
namespace {

// A pinhole camera looking along the LiDAR-frame +z axis (T_cam_lidar = identity), so test
// points are given directly in camera coordinates.
core::Camera testCamera(int width = 640, int height = 480, double f = 500) {
  core::Camera c;
  c.name = "cam";
  c.width = width;
  c.height = height;
  c.P << f, 0, width / 2.0, 0, 0, f, height / 2.0, 0, 0, 0, 1, 0;
  return c;
}

// Wall of building points at z = 20 m and a 2 x 2 m box of car points at z = 10 m in front of
// it; the LiDAR (elsewhere) also saw the wall behind the box. The label map says car inside the
// box's silhouette (u, v in 270..370 x 190..290) and building elsewhere.
struct Scene {
  std::vector<Eigen::Vector3f> points;
  std::vector<bool> is_box;
  cv::Mat labels;
};

Scene wallAndBox() {
  Scene s;
  for (float x = -8; x <= 8; x += 0.1f)
    for (float y = -6; y <= 6; y += 0.1f) {
      s.points.emplace_back(x, y, 20.f);
      s.is_box.push_back(false);
    }
  for (float x = -1; x <= 1; x += 0.05f)
    for (float y = -1; y <= 1; y += 0.05f) {
      s.points.emplace_back(x, y, 10.f);
      s.is_box.push_back(true);
    }
  s.labels = cv::Mat(480, 640, CV_16UC1, cv::Scalar(50));
  s.labels(cv::Rect(270, 190, 101, 101)).setTo(10);
  return s;
}

// Pixel of a camera-frame point.
cv::Point pixelOf(const Eigen::Vector3f& p, const core::Camera& c) {
  return {static_cast<int>(c.P(0, 0) * p.x() / p.z() + c.P(0, 2)),
          static_cast<int>(c.P(1, 1) * p.y() / p.z() + c.P(1, 2))};
}

TEST(Lifting, HiddenWallPointsAreDroppedAndVisibleOnesLabelled) {
  const core::Camera cam = testCamera();
  const Scene s = wallAndBox();
  LiftingConfig config;  // 5 x 5 window, 0.5 m margin
  const LiftResult r = lift(s.points, {{&cam, s.labels, Eigen::Isometry3d::Identity()}}, config);
  const cv::Rect inner(273, 193, 95, 95);     // silhouette shrunk by more than the window
  const cv::Rect outer(267, 187, 107, 107);   // grown by more than the window
  int hidden = 0, hidden_dropped = 0, clear = 0, clear_right = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const cv::Point px = pixelOf(s.points[i], cam);
    if (!cv::Rect(0, 0, 640, 480).contains(px)) {
      EXPECT_EQ(r.view[i], PointView::kOutside);
      continue;
    }
    if (s.is_box[i]) {
      EXPECT_EQ(r.view[i], PointView::kVisible);
      EXPECT_EQ(r.labels[i], 10);
    } else if (inner.contains(px)) {
      ++hidden;
      hidden_dropped += r.view[i] == PointView::kOccluded && r.labels[i] == 0;
    } else if (!outer.contains(px)) {
      ++clear;
      clear_right += r.view[i] == PointView::kVisible && r.labels[i] == 50;
    }
  }
  ASSERT_GT(hidden, 500);
  EXPECT_EQ(hidden_dropped, hidden);
  EXPECT_EQ(clear_right, clear);
  EXPECT_EQ(r.occluded, static_cast<std::size_t>(std::count(r.view.begin(), r.view.end(),
                                                            PointView::kOccluded)));
  EXPECT_GE(r.occluded, static_cast<std::size_t>(hidden));

  // Without the mask the hidden wall points take the box's label: the error the mask prevents.
  config.occlusion_mask = false;
  const LiftResult raw = lift(s.points, {{&cam, s.labels, Eigen::Isometry3d::Identity()}}, config);
  EXPECT_EQ(raw.occluded, 0u);
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (!s.is_box[i] && inner.contains(pixelOf(s.points[i], cam))) {
      EXPECT_EQ(raw.labels[i], 10);
    }
  }
}

// Independent brute-force reference of Eq. 1 over random points in a small image.
TEST(Lifting, MatchesBruteForceVisibilityRule) {
  const core::Camera cam = testCamera(64, 48, 40);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(-0.75f, 0.75f), uy(-0.55f, 0.55f), ud(2.f, 30.f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i) {
    const float d = ud(rng);
    pts.emplace_back(ux(rng) * d, uy(rng) * d, d);
  }
  pts.emplace_back(0.f, 0.f, -5.f);  // behind the camera
  pts.emplace_back(0.f, 0.f, 0.2f);  // nearer than min_depth_m
  cv::Mat labels(48, 64, CV_16UC1, cv::Scalar(40));
  for (int w : {0, 1, 3})
    for (int h : {0, 2}) {
      LiftingConfig config;
      config.neighbourhood_half_width_px = w;
      config.neighbourhood_half_height_px = h;
      const LiftResult r = lift(pts, {{&cam, labels, Eigen::Isometry3d::Identity()}}, config);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (pts[i].z() < config.min_depth_m) {
          EXPECT_EQ(r.view[i], PointView::kOutside);
          continue;
        }
        const cv::Point pi = pixelOf(pts[i], cam);
        if (!cv::Rect(0, 0, 64, 48).contains(pi)) {
          EXPECT_EQ(r.view[i], PointView::kOutside);
          continue;
        }
        float nearest = std::numeric_limits<float>::infinity();
        for (const auto& q : pts) {
          if (q.z() < config.min_depth_m) continue;
          const cv::Point pq = pixelOf(q, cam);
          if (!cv::Rect(0, 0, 64, 48).contains(pq)) continue;
          if (std::abs(pq.x - pi.x) <= w && std::abs(pq.y - pi.y) <= h)
            nearest = std::min(nearest, q.z());
        }
        const bool visible = pts[i].z() <= nearest + 0.5f;
        EXPECT_EQ(r.view[i], visible ? PointView::kVisible : PointView::kOccluded)
            << "point " << i << " w " << w << " h " << h;
      }
    }
}

TEST(Lifting, SeveralCamerasTheMostCentralViewWins) {
  const core::Camera a = testCamera(), b = testCamera();
  cv::Mat la(480, 640, CV_16UC1, cv::Scalar(50)), lb(480, 640, CV_16UC1, cv::Scalar(70));
  // Camera b sits 4 m right of a (+x). Point 0 (u = 445 in a, 245 in b) is nearer a's right
  // border than to any border of b; point 1 (u = 370 in a, 170 in b) is more central in a;
  // point 2 falls in a's image only.
  Eigen::Isometry3d T_b = Eigen::Isometry3d::Identity();
  T_b.translation() = Eigen::Vector3d(-4, 0, 0);
  const std::vector<Eigen::Vector3f> pts = {{2.5f, 0, 10}, {1.0f, 0, 10}, {-2.5f, 0, 10}};
  const std::vector<CameraView> views = {{&a, la, Eigen::Isometry3d::Identity()}, {&b, lb, T_b}};
  const LiftResult r = lift(pts, views);
  EXPECT_EQ(r.labels[0], 70);
  EXPECT_EQ(r.camera[0], 1);
  EXPECT_EQ(r.labels[1], 50);
  EXPECT_EQ(r.camera[1], 0);
  EXPECT_EQ(r.labels[2], 50);  // only in a's image
  EXPECT_EQ(r.inside, 3u);
}

TEST(Lifting, OccludedInOneViewVisibleInAnotherIsVisible) {
  const core::Camera a = testCamera(), b = testCamera();
  cv::Mat la(480, 640, CV_16UC1, cv::Scalar(50)), lb(480, 640, CV_16UC1, cv::Scalar(72));
  // In a, the far point sits right behind the near one; b looks from 3 m to the left, where the
  // two points fall on different pixels.
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 5}, {0, 0, 15}};
  Eigen::Isometry3d T_b = Eigen::Isometry3d::Identity();
  T_b.translation() = Eigen::Vector3d(3, 0, 0);
  const LiftResult only_a = lift(pts, {{&a, la, Eigen::Isometry3d::Identity()}});
  EXPECT_EQ(only_a.view[1], PointView::kOccluded);
  EXPECT_EQ(only_a.labels[1], 0);
  const LiftResult both = lift(pts, {{&a, la, Eigen::Isometry3d::Identity()}, {&b, lb, T_b}});
  EXPECT_EQ(both.view[1], PointView::kVisible);
  EXPECT_EQ(both.labels[1], 72);
  EXPECT_EQ(both.camera[1], 1);
  EXPECT_EQ(both.occluded, 0u);
}

TEST(Lifting, EgoMotionToTheExposureMovesTheProjection) {
  const core::Camera cam = testCamera();
  cv::Mat labels(480, 640, CV_16UC1, cv::Scalar(50));
  labels.colRange(320, 640).setTo(40);  // right half road
  const std::vector<Eigen::Vector3f> pts = {{-0.1f, 0, 10}};  // u = 315: building
  EXPECT_EQ(lift(pts, {{&cam, labels, Eigen::Isometry3d::Identity()}}).labels[0], 50);
  // Between the scan time and the exposure the ego moved 0.3 m to the left: the point is now
  // 0.2 m right of the axis (u = 330).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, 0, 0);
  EXPECT_EQ(lift(pts, {{&cam, labels, T}}).labels[0], 40);
}

TEST(Lifting, RejectsMismatchedLabelMaps) {
  const core::Camera cam = testCamera();
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 5}};
  EXPECT_THROW(lift(pts, {{&cam, cv::Mat(10, 10, CV_16UC1), {}}}), std::invalid_argument);
  EXPECT_THROW(lift(pts, {{&cam, cv::Mat(480, 640, CV_8UC1), {}}}), std::invalid_argument);
  EXPECT_THROW(lift(pts, {{nullptr, cv::Mat(480, 640, CV_16UC1), {}}}), std::invalid_argument);
}

}  // namespace
}  // namespace unilips::image
