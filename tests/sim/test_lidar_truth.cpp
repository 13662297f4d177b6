// The simulator's per-point ground truth is self-consistent.
#include <gtest/gtest.h>

#include <map>

#include "sim_fixture.hpp"
#include "unilips/core/labels.hpp"

using namespace unilips;
using sim::testing::SimFixture;

// Each point's label is the label of the surface its ray hit: re-casting the ray from the
// sensor pose at the point's own time along the point's direction finds the same surface at
// the same range, within the range noise.
TEST(LidarTruth, PointLabelIsTheSurfaceItsRayHit) {
  auto& f = SimFixture::get();
  const sim::Sweep s = f.sweep(3);
  const double t0 = 3 / f.lidar.rate_hz;
  int checked = 0, label_match = 0, range_ok = 0;
  for (std::size_t i = 0; i < s.cloud.size(); i += 97) {
    const double t = t0 + s.cloud.time_s[i];
    f.caster->setTime(t);  // actors where they were when this point was measured
    const Eigen::Isometry3f T = f.T_world_lidar(t).cast<float>();
    const Eigen::Vector3f p = s.cloud.xyz[i];
    const Eigen::Vector3f d = T.linear() * p.normalized();
    const auto hit = f.caster->cast(T.translation(), d, f.lidar.min_range_m, f.lidar.max_range_m);
    ++checked;
    if (!hit) continue;
    if (core::makeLabel(hit->tag.label, hit->tag.instance) == s.labels[i]) ++label_match;
    if (std::abs(hit->range_m - p.norm()) < 5 * f.lidar.range_noise_m) ++range_ok;
  }
  ASSERT_GT(checked, 1000);
  // Actor poses inside a time slice differ from the exact point time by < 0.15 ms, so nearly
  // every ray finds its surface again; a few grazing hits on edges may differ.
  EXPECT_GT(label_match, 0.995 * checked);
  EXPECT_GT(range_ok, 0.99 * checked);
}

// Every moving-* point lies inside its instance's box at its own timestamp, and parked
// vehicles are never moving-*.
TEST(LidarTruth, MovingPointsInsideTheirBoxesParkedNeverMoving) {
  auto& f = SimFixture::get();
  std::map<uint16_t, const sim::Actor*> by_id;
  for (const auto& a : f.world.actors) by_id[a.track_id] = &a;
  int moving_points = 0, inside = 0, parked_points = 0;
  for (int frame : {0, 10}) {
    const sim::Sweep s = f.sweep(frame);
    const double t0 = frame / f.lidar.rate_hz;
    for (std::size_t i = 0; i < s.cloud.size(); ++i) {
      const uint16_t sem = core::semanticOf(s.labels[i]), inst = core::instanceOf(s.labels[i]);
      if (!core::isMovable(sem)) continue;
      ASSERT_TRUE(by_id.count(inst)) << "movable point without an actor, label " << sem;
      const sim::Actor& a = *by_id[inst];
      if (!a.moving) {
        ++parked_points;
        EXPECT_FALSE(core::isMoving(sem)) << "parked vehicle " << inst << " labelled " << sem;
        continue;
      }
      EXPECT_TRUE(core::isMoving(sem)) << "moving actor " << inst << " labelled " << sem;
      const double t = t0 + s.cloud.time_s[i];
      const Eigen::Vector3d p_world = f.T_world_lidar(t) * s.cloud.xyz[i].cast<double>();
      ++moving_points;
      // Margin: 4 sigma of range noise plus the 0.15 ms time-slice quantisation.
      if (sim::insideBox(a, t, p_world, 0.1)) ++inside;
    }
  }
  ASSERT_GT(moving_points, 200);
  ASSERT_GT(parked_points, 1000);
  EXPECT_GE(inside, moving_points - moving_points / 1000);
}

// Motion distortion: with the ego moving, a static point's recorded position differs from the
// position a single frame-time pose would give, by about speed x time offset.
TEST(LidarTruth, SweepIsMotionDistorted) {
  auto& f = SimFixture::get();
  const sim::Sweep s = f.sweep(5);
  const double t0 = 5 / f.lidar.rate_hz, tf = t0 + 0.05;
  double max_shift = 0;
  for (std::size_t i = 0; i < s.cloud.size(); i += 50) {
    const double t = t0 + s.cloud.time_s[i];
    const Eigen::Vector3d exact = f.T_world_lidar(t) * s.cloud.xyz[i].cast<double>();
    const Eigen::Vector3d naive = f.T_world_lidar(tf) * s.cloud.xyz[i].cast<double>();
    max_shift = std::max(max_shift, (exact - naive).norm());
  }
  const double speed = f.world.ego.motion(tf).velocity_world.norm();
  EXPECT_GT(max_shift, 0.8 * speed * 0.05);  // half a sweep at the ego speed
  EXPECT_LT(max_shift, 1.5 * speed * 0.05 + 0.2);
}
