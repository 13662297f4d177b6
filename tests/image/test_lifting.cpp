#include <gtest/gtest.h>

#include <cmath>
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
  LiftingConfig config;  // the paper's rule (Eq. 1): 5 x 5 window, 0.5 m margin
  config.rule = VisibilityRule::kPaper;
  config.neighbourhood_half_width_px = config.neighbourhood_half_height_px = 2;
  config.visibility_margin_per_m = 0;
  const LiftResult r = lift(s.points, {{&cam, s.labels, Eigen::Isometry3d::Identity()}}, config);
  const cv::Rect inner(273, 193, 95, 95);    // silhouette shrunk by more than the window
  const cv::Rect outer(267, 187, 107, 107);  // grown by more than the window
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
  EXPECT_EQ(r.occluded, static_cast<std::size_t>(
                            std::count(r.view.begin(), r.view.end(), PointView::kOccluded)));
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

// Independent brute-force reference of both rules over random points in a small image.
bool bruteForceHidden(const std::vector<Eigen::Vector3f>& pts, std::size_t i,
                      const core::Camera& cam, const LiftingConfig& c) {
  const int w = c.neighbourhood_half_width_px, h = c.neighbourhood_half_height_px;
  const float limit = pts[i].z() - static_cast<float>(c.visibility_margin_m +
                                                      c.visibility_margin_per_m * pts[i].z());
  const cv::Point pi = pixelOf(pts[i], cam);
  bool same = false, up = false, down = false, left = false, right = false, any = false;
  for (const auto& q : pts) {
    if (q.z() < c.min_depth_m || !(q.z() < limit)) continue;
    const cv::Point pq = pixelOf(q, cam);
    if (!cv::Rect(0, 0, cam.width, cam.height).contains(pq)) continue;
    const int du = pq.x - pi.x, dv = pq.y - pi.y;
    if (std::abs(du) > w || std::abs(dv) > h) continue;
    any = true;
    same = same || (du == 0 && dv == 0);
    if (std::abs(du) <= 1) up = up || dv < 0, down = down || dv > 0;
    if (std::abs(dv) <= 1) left = left || du < 0, right = right || du > 0;
  }
  if (c.rule == VisibilityRule::kPaper) return any;
  return same || (up && down) || (left && right);
}

TEST(Lifting, MatchesBruteForceVisibilityRules) {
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
  int checked = 0, occluded = 0;
  for (auto rule : {VisibilityRule::kPaper, VisibilityRule::kSurrounded})
    for (double per_m : {0.0, 0.05})
      for (int w : {0, 1, 3})
        for (int h : {0, 2, 4}) {
          LiftingConfig config;
          config.rule = rule;
          config.visibility_margin_per_m = per_m;
          config.neighbourhood_half_width_px = w;
          config.neighbourhood_half_height_px = h;
          const LiftResult r = lift(pts, {{&cam, labels, Eigen::Isometry3d::Identity()}}, config);
          for (std::size_t i = 0; i < pts.size(); ++i) {
            if (pts[i].z() < config.min_depth_m ||
                !cv::Rect(0, 0, 64, 48).contains(pixelOf(pts[i], cam))) {
              EXPECT_EQ(r.view[i], PointView::kOutside);
              continue;
            }
            const bool hidden = bruteForceHidden(pts, i, cam, config);
            ++checked;
            occluded += hidden;
            ASSERT_EQ(r.view[i], hidden ? PointView::kOccluded : PointView::kVisible)
                << "point " << i << " rule " << int(rule) << " w " << w << " h " << h;
          }
        }
  EXPECT_GT(occluded, checked / 20);            // the random scene has plenty of hidden points ...
  EXPECT_GT(checked - occluded, checked / 20);  // ... and of visible ones
}

// A flat road seen from 1.7 m with LiDAR-like rows 0.3 deg apart (~4 px in the image): each
// point's row below is more than 0.5 m nearer from ~13 m on. The paper's rule with a window
// reaching the next row drops such points although nothing covers them; the surrounded rule keeps
// them all, and still drops the road behind a pole.
TEST(Lifting, SurroundedRuleKeepsGrazingSurfacesAndDropsCoveredPoints) {
  const core::Camera cam = testCamera(1242, 375, 721);
  std::vector<Eigen::Vector3f> pts;
  for (double elev = -2.0; elev > -24.0; elev -= 0.3) {  // deg below the optical axis
    const double z = 1.7 / std::tan(-elev * M_PI / 180.0);
    if (z > 80) continue;
    for (double az = -30; az <= 30; az += 0.17) {
      const double x = z * std::tan(az * M_PI / 180.0);
      pts.emplace_back(static_cast<float>(x), 1.7f, static_cast<float>(z));
    }
  }
  const std::size_t road = pts.size();
  // A 0.3 m wide pole 8 m ahead, sampled densely from 0 to 1.5 m above the road.
  for (float y = 1.7f; y > 0.2f; y -= 0.02f)
    for (float x = -0.15f; x <= 0.15f; x += 0.02f) pts.emplace_back(x, y, 8.f);
  cv::Mat labels(375, 1242, CV_16UC1, cv::Scalar(40));
  LiftingConfig paper;
  paper.rule = VisibilityRule::kPaper;
  paper.visibility_margin_per_m = 0;
  paper.neighbourhood_half_width_px = 1;
  paper.neighbourhood_half_height_px = 4;
  LiftingConfig ours;  // defaults: surrounded, w 1, h 4, 0.5 m + 5 % of the depth
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const LiftResult rp = lift(pts, {{&cam, labels, I}}, paper);
  const LiftResult rs = lift(pts, {{&cam, labels, I}}, ours);
  int paper_dropped = 0, ours_dropped_open = 0, behind_pole = 0, ours_behind_dropped = 0;
  for (std::size_t i = 0; i < road; ++i) {
    const double u = 721 * pts[i].x() / pts[i].z();  // pixels from the centre column
    const bool covered = pts[i].z() > 8.5 && std::abs(u) < 721 * 0.13 / 8 &&
                         721 * 1.7 / pts[i].z() < 721 * (1.7 - 0.25) / 8;
    if (covered) {
      ++behind_pole;
      ours_behind_dropped += rs.view[i] == PointView::kOccluded;
    } else if (std::abs(u) > 721 * 0.3 / 8 + 10) {
      paper_dropped += rp.view[i] == PointView::kOccluded;
      ours_dropped_open += rs.view[i] == PointView::kOccluded;
    }
  }
  EXPECT_GT(paper_dropped, 1000);  // the grazing-angle false drops
  EXPECT_EQ(ours_dropped_open, 0);
  ASSERT_GT(behind_pole, 20);
  EXPECT_EQ(ours_behind_dropped, behind_pole);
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
  labels.colRange(320, 640).setTo(40);                        // right half road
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
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_THROW(lift(pts, {{&cam, cv::Mat(10, 10, CV_16UC1), I}}), std::invalid_argument);
  EXPECT_THROW(lift(pts, {{&cam, cv::Mat(480, 640, CV_8UC1), I}}), std::invalid_argument);
  EXPECT_THROW(lift(pts, {{nullptr, cv::Mat(480, 640, CV_16UC1), I}}), std::invalid_argument);
}

TEST(Lifting, MovingIdsInLabelMapsLiftAsTheirClass) {
  const core::Camera cam = testCamera();
  cv::Mat labels(480, 640, CV_16UC1, cv::Scalar(252));  // moving-car
  labels.colRange(0, 320).setTo(254);                   // moving-person
  const std::vector<Eigen::Vector3f> pts = {{1, 0, 10}, {-1, 0, 10}};
  const LiftResult r = lift(pts, {{&cam, labels, Eigen::Isometry3d::Identity()}});
  EXPECT_EQ(r.labels[0], 10);
  EXPECT_EQ(r.labels[1], 30);
}

// One workspace carried through scans of different sizes, cameras of different image sizes and
// every rule gives what a fresh lift gives: no buffer keeps anything of the call before (a stale
// depth map would hide points, stale border distances would keep labels from other views).
TEST(Lifting, AReusedWorkspaceGivesTheResultsOfFreshBuffers) {
  const core::Camera small = testCamera(64, 48, 40), large = testCamera(160, 120, 100);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(-0.8f, 0.8f), uy(-0.6f, 0.6f), ud(1.f, 30.f);
  std::uniform_int_distribution<int> label(1, 99);
  LiftWorkspace ws;
  int compared = 0, occluded = 0;
  for (int scan = 0; scan < 12; ++scan) {
    std::vector<Eigen::Vector3f> pts;
    const int n = scan % 3 == 0 ? 4000 : 500;  // a large scan, then smaller ones
    for (int i = 0; i < n; ++i) {
      const float d = ud(rng);
      pts.emplace_back(ux(rng) * d, uy(rng) * d, d);
    }
    const core::Camera& first = scan % 2 ? small : large;
    const core::Camera& second = scan % 2 ? large : small;
    cv::Mat l1(first.height, first.width, CV_16UC1), l2(second.height, second.width, CV_16UC1);
    for (cv::Mat* l : {&l1, &l2})
      for (int r = 0; r < l->rows; ++r)
        for (int c = 0; c < l->cols; ++c) l->at<uint16_t>(r, c) = static_cast<uint16_t>(label(rng));
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.5 * scan, 0, 0);
    std::vector<CameraView> views = {{&first, l1, Eigen::Isometry3d::Identity()}};
    if (scan % 4 != 3) views.push_back({&second, l2, T});  // sometimes one view only
    LiftingConfig config;
    config.rule = scan % 2 ? VisibilityRule::kPaper : VisibilityRule::kSurrounded;
    config.occlusion_mask = scan % 5 != 4;
    config.neighbourhood_half_width_px = scan % 3;
    config.neighbourhood_half_height_px = 1 + scan % 4;
    const LiftResult fresh = lift(pts, views, config);
    const LiftResult reused = lift(pts, views, config, ws);
    ASSERT_EQ(reused.labels, fresh.labels) << "scan " << scan;
    ASSERT_EQ(reused.view, fresh.view) << "scan " << scan;
    ASSERT_EQ(reused.camera, fresh.camera) << "scan " << scan;
    EXPECT_EQ(reused.inside, fresh.inside);
    EXPECT_EQ(reused.occluded, fresh.occluded);
    compared += static_cast<int>(fresh.inside);
    occluded += static_cast<int>(fresh.occluded);
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(occluded, 1000);  // the visibility test did drop points
}

}  // namespace
}  // namespace unilips::image
