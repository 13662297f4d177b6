// The other scene kinds: the highway with the long-range LiDAR, and the closed urban loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "unilips/core/labels.hpp"
#include "unilips/sim/ground_truth.hpp"
#include "unilips/sim/lidar.hpp"
#include "unilips/sim/raycaster.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;

TEST(Scenes, HighwayLongRangeSeesFarAndFastTraffic) {
  sim::SimConfig c;
  c.world.scene = sim::SceneKind::kHighway;
  c.lidar = "longrange";
  c.frames = 5;
  const sim::World world = sim::worldFor(c);
  EXPECT_NEAR(world.ego.speed_m_s, 25.0, 1e-9);
  const auto lidar = sim::lidarPreset("longrange");
  EXPECT_GE(lidar.elevations_deg.size(), 128u);
  EXPECT_GE(lidar.max_range_m, 250.f);
  sim::RayCaster caster(world);
  const auto sweep = simulateSweep(world, caster, lidar, sim::rigTveloImu().inverse(), 0.2, 5);
  int beyond_150 = 0, moving = 0;
  std::set<uint16_t> classes;
  for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
    beyond_150 += sweep.cloud.xyz[i].head<2>().norm() > 150.f;
    const uint16_t sem = core::semanticOf(sweep.labels[i]);
    moving += core::isMoving(sem);
    classes.insert(sem);
  }
  EXPECT_GT(beyond_150, 500);
  EXPECT_GT(moving, 200);
  for (uint16_t id : {40, 60, 72, 70, 71, 51, 80, 81})
    EXPECT_TRUE(classes.count(id)) << core::labelName(id);
  // Highway traffic is fast.
  double max_speed = 0;
  for (const auto& a : world.actors) max_speed = std::max(max_speed, a.trajectory.speed_m_s);
  EXPECT_GT(max_speed, 25.0);
}

TEST(Scenes, UrbanHasEveryStaticClassAndTheLoopCloses) {
  sim::SimConfig c;
  c.world.loop = true;
  c.frames = 10;
  const sim::World world = sim::worldFor(c);
  std::set<uint16_t> classes;
  for (const auto& t : world.static_mesh.tags) classes.insert(t.label);
  for (uint16_t id : {10, 18, 40, 44, 48, 49, 50, 51, 52, 60, 70, 71, 72, 80, 81, 99})
    EXPECT_TRUE(classes.count(id)) << core::labelName(id);
  std::set<uint16_t> movers;
  for (const auto& a : world.actors)
    if (a.moving) movers.insert(a.label);
  for (uint16_t id : {10, 18, 30, 31}) EXPECT_TRUE(movers.count(id)) << core::labelName(id);
  ASSERT_TRUE(world.ego.path.closed());
  const double L = world.ego.path.length();
  const auto a = world.ego.path.at(world.ego.s0_m), b = world.ego.path.at(world.ego.s0_m + L);
  EXPECT_LT((a.xy - b.xy).norm(), 1e-6);
  EXPECT_GT(L, 4 * (c.world.block_m - 20));
}
