// Highway scene: a long straight road along +x, three 3.75 m lanes per direction split by a
// median guard rail, shoulders, guard rails, terrain, rows of trees, poles, gantry signs and a
// few distant buildings: long range, fast traffic (the paper's long-range setting).
#include <cmath>

#include "unilips/core/labels.hpp"
#include "unilips/sim/random.hpp"
#include "unilips/sim/street_furniture.hpp"
#include "unilips/sim/traffic.hpp"
#include "unilips/sim/world.hpp"

namespace unilips::sim {
namespace lbl = core::label;
namespace {}  // namespace

World makeHighwayWorld(const WorldConfig& c) {
  std::mt19937_64 rng(c.seed * 104729 + 3);
  World world;
  world.scene = SceneKind::kHighway;
  const double speed = c.ego_speed_m_s > 0 ? c.ego_speed_m_s : 25.0;
  const double drive = speed * c.duration_s * 1.2 + 10;
  const float x0 = static_cast<float>(-c.roi_m), x1 = static_cast<float>(drive + c.roi_m);
  world.ego.path = Path::line({0, -5.625}, 0, drive);
  world.ego.speed_m_s = speed;
  world.ego.speed_wave_m_s = 0.04 * speed;
  world.ego.wave_period_s = 12;
  world.ego.z_m = kEgoBodyHeight;
  world.ego.sway_rad = 0.003;

  Mesh& m = world.static_mesh;
  const float road = 11.25f, shoulder = 13.75f, side = static_cast<float>(c.roi_m);
  for (float x = x0; x < x1; x += 100) {
    const float xe = std::min(x + 100, x1);
    addGroundPatch(m, x, -shoulder, xe, shoulder, 0, 1.5f, 0.01f, surfaceTag(lbl::kRoad), rng);
    for (float s : {-1.f, 1.f}) {
      addGroundPatch(m, x, s < 0 ? -side : shoulder, xe, s < 0 ? -shoulder : side, -0.1f, 4.0f,
                     0.15f, surfaceTag(lbl::kTerrain), rng);
      for (float y : {3.75f, 7.5f})  // dashed lane dividers
        for (float a = x; a + 6 < xe; a += 18)
          addQuad(m, {a, s * y - 0.08f, 0.012f}, {a + 6, s * y - 0.08f, 0.012f},
                  {a + 6, s * y + 0.08f, 0.012f}, {a, s * y + 0.08f, 0.012f},
                  surfaceTag(lbl::kLaneMarking));
      addQuad(m, {x, s * road - 0.1f, 0.012f}, {xe, s * road - 0.1f, 0.012f},
              {xe, s * road + 0.1f, 0.012f}, {x, s * road + 0.1f, 0.012f},
              surfaceTag(lbl::kLaneMarking));
      addFence(m, {x, s * (shoulder + 0.3f), 0}, {xe, s * (shoulder + 0.3f), 0}, 0.8f, true);
    }
    addFence(m, {x, 0, 0}, {xe, 0, 0}, 0.9f, true);  // median guard rail
  }
  for (float x = x0; x < x1; x += 50) {
    for (float s : {-1.f, 1.f})
      addStreetLight(m, {x, s * (shoulder + 1.2f), 0}, s < 0 ? M_PI / 2 : -M_PI / 2);
  }
  for (float x = x0 + 150; x < x1; x += 350) {  // gantry with signs over the ego carriageway
    for (float y : {-shoulder - 1, 1.f})
      addCylinder(m, {x, y, 0}, 0.25f, 7, 8, surfaceTag(lbl::kPole));
    addBox(m, {x, -shoulder / 2, 6.5f}, {0.4f, shoulder + 2, 0.5f}, 0, surfaceTag(lbl::kPole));
    for (float y : {-2.f, -6.f, -10.f})
      addBox(m, {x - 0.3f, y, 4.8f}, {0.05f, 3.2f, 1.7f}, 0, surfaceTag(lbl::kTrafficSign));
  }
  for (float s : {-1.f, 1.f}) {
    for (float x = x0; x < x1; x += uniformIn(rng, 6, 16)) {
      const float y = s * uniformIn(rng, 18, 45);
      if (uniformIn(rng, 0, 1) < 0.65f)
        addTree(m, {x, y, -0.1f}, uniformIn(rng, 1.0f, 1.8f), rng);
      else
        addBush(m, {x, y, -0.1f}, uniformIn(rng, 0.8f, 2.0f), rng);
    }
    for (float x = x0; x < x1; x += uniformIn(rng, 80, 200))
      addBuilding(m, {x, s * uniformIn(rng, 70, 140), -0.1f},
                  {uniformIn(rng, 15, 40), uniformIn(rng, 12, 30), uniformIn(rng, 6, 18)},
                  uniformIn(rng, -0.2f, 0.2f));
    for (float x = x0; x < x1; x += uniformIn(rng, 120, 300))
      addTrafficSign(m, {x, s * (shoulder + 2.0f), 0}, s < 0 ? 0.f : static_cast<float>(M_PI), rng);
  }
  InstanceCounter ids;
  addHighwayTraffic(world, c, x0, x1, ids, rng);
  return world;
}

}  // namespace unilips::sim
