#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "unilips/outputs/densify/occlusion_culling.hpp"

namespace {

using unilips::densify::CullingConfig;
using unilips::densify::CullingRule;
using unilips::densify::visibleMask;

CullingConfig withRule(CullingRule rule) {
  CullingConfig c;
  c.rule = rule;
  return c;
}

// Scene seen from the origin: the front face of a box, x = 10 m, |y|, |z| <= 1 m (sampled every
// 1 cm, i.e. ~6 samples per 0.2 deg bin), in front of a wall at x = 20 m, |y| <= 6 m, |z| <= 4 m
// (every 2 cm). The box's shadow on the wall is exactly |y|, |z| <= 2 m.
struct WallScene {
  std::vector<Eigen::Vector3f> points;
  std::size_t first_wall = 0;
};

WallScene wallBehindBox() {
  WallScene s;
  for (int i = -100; i <= 100; ++i)
    for (int j = -100; j <= 100; ++j) s.points.emplace_back(10.f, 0.01f * i, 0.01f * j);
  s.first_wall = s.points.size();
  for (int i = -300; i <= 300; ++i)
    for (int j = -200; j <= 200; ++j) s.points.emplace_back(20.f, 0.02f * i, 0.02f * j);
  return s;
}

enum class Shade { inside, outside, border };

// Analytic shadow test by the ray from the origin through p crossing the plane x = 10 m. Within
// `band_m` of the box outline there the binned answer may go either way and is not asserted.
Shade shadeOf(const Eigen::Vector3f& p, double band_m) {
  const double y = 10.0 * p.y() / p.x(), z = 10.0 * p.z() / p.x();
  const double edge = std::max(std::abs(y), std::abs(z));
  if (edge <= 1.0 - band_m) return Shade::inside;
  if (edge > 1.0 + band_m) return Shade::outside;
  return Shade::border;
}

struct ShadowCounts {
  std::size_t inside = 0, inside_kept = 0, outside = 0, outside_kept = 0, border = 0;
  std::size_t box = 0, box_kept = 0;
};

ShadowCounts countShadow(const WallScene& s, const std::vector<uint8_t>& mask) {
  ShadowCounts c;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (i < s.first_wall) {
      ++c.box;
      c.box_kept += mask[i];
      continue;
    }
    // A bin partly covered by the box lies within one bin diagonal (0.2 deg x sqrt 2 = 4.9 cm
    // at 10 m) of the outline: the band is 1.25 diagonals.
    switch (shadeOf(s.points[i], 0.06)) {
      case Shade::inside:
        ++c.inside;
        c.inside_kept += mask[i];
        break;
      case Shade::outside:
        ++c.outside;
        c.outside_kept += mask[i];
        break;
      case Shade::border:
        ++c.border;
        break;
    }
  }
  return c;
}

TEST(OcclusionCulling, WallShadowOfABoxMatchesTheAnalyticShadow) {
  const WallScene s = wallBehindBox();
  for (CullingRule rule :
       {CullingRule::adaptive, CullingRule::fixed, CullingRule::zbuffer, CullingRule::none}) {
    const std::vector<uint8_t> mask = visibleMask(s.points, withRule(rule));
    ASSERT_EQ(mask.size(), s.points.size());
    const ShadowCounts c = countShadow(s, mask);
    SCOPED_TRACE(static_cast<int>(rule));
    // Off the shadow the wall is the nearest surface; within a bin its range varies by < 4 cm
    // (incidence <= 20 deg), inside even the z-buffer's 5 cm, so every rule keeps it whole.
    // Shadow |y|, |z| <= 2 m at 2 cm: ~35700 points deep inside, ~9600 in the band.
    EXPECT_GT(c.inside, 35000u);
    EXPECT_LT(c.border, c.inside / 3);
    EXPECT_EQ(c.box_kept, c.box);  // the box front face is the nearest surface everywhere
    EXPECT_EQ(c.outside_kept, c.outside);
    EXPECT_EQ(c.inside_kept, rule == CullingRule::none ? c.inside : 0u);
  }
}

// Flat ground 1.7 m below the sensor, x in [3, 30] m, |y| <= 5 m, every 5 cm: within one 0.2 deg
// elevation bin the range grows by about r^2 * 0.0035 / 1.7 (0.8 m at 20 m, 1.9 m at 30 m).
std::vector<Eigen::Vector3f> groundPlane() {
  std::vector<Eigen::Vector3f> g;
  for (int i = 60; i <= 600; ++i)
    for (int j = -100; j <= 100; ++j) g.emplace_back(0.05f * i, 0.05f * j, -1.7f);
  return g;
}

double keptShare(const std::vector<uint8_t>& mask) {
  std::size_t kept = 0;
  for (uint8_t m : mask) kept += m;
  return static_cast<double>(kept) / static_cast<double>(mask.size());
}

TEST(OcclusionCulling, GrazingGroundSurvivesTheAdaptiveRuleButNotTheZbuffer) {
  const std::vector<Eigen::Vector3f> ground = groundPlane();
  const double adaptive = keptShare(visibleMask(ground, withRule(CullingRule::adaptive)));
  const double fixed = keptShare(visibleMask(ground, withRule(CullingRule::fixed)));
  const double zbuffer = keptShare(visibleMask(ground, withRule(CullingRule::zbuffer)));
  std::printf("ground kept: adaptive %.4f, fixed (1 m) %.4f, zbuffer %.4f of %zu points\n",
              adaptive, fixed, zbuffer, ground.size());
  // T(r) = 1 + 0.05 r exceeds the in-bin depth spread up to 30 m: nothing is culled.
  EXPECT_EQ(adaptive, 1.0);
  // 1 m fixed: the spread exceeds 1 m beyond ~22 m, so part of the far ground goes.
  EXPECT_LT(fixed, 1.0);
  EXPECT_GT(fixed, 0.7);
  // One surface per bin: the far ground, many rows per bin, is thinned to its nearest rows.
  EXPECT_LT(zbuffer, 0.5);
}

// Two points on one ray: the far one is kept iff r2 <= r1 + T(r2).
std::vector<uint8_t> onRay(double r1, double r2, const CullingConfig& c) {
  const Eigen::Vector3f dir = Eigen::Vector3f(0.6f, 0.3f, -0.1f).normalized();
  return visibleMask({dir * static_cast<float>(r1), dir * static_cast<float>(r2)}, c);
}

TEST(OcclusionCulling, ThresholdsOnOneRayAreThoseOfEachRule) {
  CullingConfig c = withRule(CullingRule::adaptive);
  c.alpha = 0.1;  // kept while r2 <= (10 + 1) / (1 - 0.1) = 12.222 m
  EXPECT_EQ(onRay(10.0, 12.20, c), (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(onRay(10.0, 12.25, c), (std::vector<uint8_t>{1, 0}));
  c.rule = CullingRule::fixed;
  c.fixed_threshold_m = 0.5;
  EXPECT_EQ(onRay(10.0, 10.49, c), (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(onRay(10.0, 10.51, c), (std::vector<uint8_t>{1, 0}));
  c.rule = CullingRule::zbuffer;
  EXPECT_EQ(onRay(10.0, 10.04, c), (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(onRay(10.0, 10.06, c), (std::vector<uint8_t>{1, 0}));
  c.rule = CullingRule::none;
  EXPECT_EQ(onRay(10.0, 100.0, c), (std::vector<uint8_t>{1, 1}));
}

TEST(OcclusionCulling, NearAndInvalidPointsNeitherOccludeNorSurvive) {
  CullingConfig c = withRule(CullingRule::adaptive);
  c.min_range_m = 1.0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> pts = {{0.5f, 0.f, 0.f}, {nan, 0.f, 0.f}, {30.f, 0.f, 0.f}};
  EXPECT_EQ(visibleMask(pts, c), (std::vector<uint8_t>{0, 0, 1}));
  c.rule = CullingRule::none;
  EXPECT_EQ(visibleMask(pts, c), (std::vector<uint8_t>{1, 1, 1}));
}

TEST(OcclusionCulling, PointsStraightBehindTheSensorShareOneBin) {
  // Azimuth +180 deg (y = +0) and -180 deg (y = -0) are one direction and land in one bin.
  const std::vector<Eigen::Vector3f> pts = {{-10.f, 0.f, 0.f}, {-20.f, -0.f, 0.f}};
  EXPECT_EQ(visibleMask(pts, withRule(CullingRule::adaptive)), (std::vector<uint8_t>{1, 0}));
}

TEST(OcclusionCulling, ConcurrentCallsGiveTheSequentialResult) {
  // Each call keeps per-thread scratch between frames: callers on several threads, with frames
  // of different sizes, must still get exactly the single-call masks.
  const WallScene wall = wallBehindBox();
  const std::vector<Eigen::Vector3f> ground = groundPlane();
  const CullingConfig c = withRule(CullingRule::adaptive);
  const std::vector<uint8_t> wall_mask = visibleMask(wall.points, c);
  const std::vector<uint8_t> ground_mask = visibleMask(ground, c);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < 3; ++k) {
        const bool use_wall = (t + k) % 2 == 0;
        const auto mask = visibleMask(use_wall ? wall.points : ground, c);
        mismatches[t] += mask != (use_wall ? wall_mask : ground_mask);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

TEST(OcclusionCulling, RejectsBadBinsAndThresholds) {
  CullingConfig c;
  c.azimuth_bin_deg = 0.0;
  EXPECT_THROW(visibleMask({}, c), std::invalid_argument);
  c = CullingConfig{};
  c.alpha = -0.1;
  EXPECT_THROW(visibleMask({}, c), std::invalid_argument);
}

}  // namespace
