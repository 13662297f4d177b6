#include <gtest/gtest.h>

#include <cmath>

#include "unilips/sim/path.hpp"

using namespace unilips::sim;

// A right-angle corner rounded with radius R: length = two legs minus 2R plus a quarter circle.
TEST(Path, RoundedCornerGeometry) {
  const double R = 9;
  const Path p = Path::fromCorners({{0, 0}, {50, 0}, {50, 40}}, R);
  EXPECT_NEAR(p.length(), 50 + 40 - 2 * R + M_PI / 2 * R, 1e-9);
  EXPECT_NEAR(p.at(0).heading, 0, 1e-12);
  EXPECT_NEAR(p.at(p.length()).heading, M_PI / 2, 1e-9);
  EXPECT_LT((p.at(p.length()).xy - Eigen::Vector2d(50, 40)).norm(), 1e-9);
  // Continuity across the arc ends.
  for (double s : {50 - R, 50 - R + M_PI / 2 * R}) {
    EXPECT_LT((p.at(s - 1e-6).xy - p.at(s + 1e-6).xy).norm(), 1e-5);
    EXPECT_NEAR(p.at(s - 1e-6).heading, p.at(s + 1e-6).heading, 1e-5);
  }
  // Mid-arc point lies R from the arc centre (50 - R, R).
  const PathPoint mid = p.at(50 - R + M_PI / 4 * R);
  EXPECT_NEAR((mid.xy - Eigen::Vector2d(50 - R, R)).norm(), R, 1e-9);
}

TEST(Path, ClosedLoopReturnsToStart) {
  const Path p = Path::fromCorners({{0, 0}, {60, 0}, {60, 60}, {0, 60}}, 8, true);
  EXPECT_NEAR(p.length(), 4 * (60 - 16) + 2 * M_PI * 8, 1e-9);
  EXPECT_LT((p.at(0).xy - p.at(p.length()).xy).norm(), 1e-9);
  EXPECT_LT((p.at(5).xy - p.at(5 + p.length()).xy).norm(), 1e-9);
}

// On a circle at constant speed the numerical motion equals the analytic one.
TEST(Trajectory, MotionOnACircle) {
  Trajectory tr;
  const double R = 9, v = 10;
  tr.path = Path::fromCorners({{0, 0}, {100, 0}, {100, 100}}, R);
  tr.speed_m_s = v;
  tr.s0_m = 100 - R + 1;  // on the arc
  const Motion m = tr.motion(0.2);
  EXPECT_NEAR(m.velocity_world.norm(), v, 1e-5);
  EXPECT_NEAR(m.accel_world.norm(), v * v / R, 1e-3);
  EXPECT_NEAR(m.omega_body.z(), v / R, 1e-5);
}
