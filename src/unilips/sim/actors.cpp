// Materials, actor bodies and the scene dispatch of the world generator.
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/sim/world.hpp"

namespace unilips::sim {
namespace lbl = core::label;

SceneKind parseScene(const std::string& name) {
  if (name == "urban") return SceneKind::kUrban;
  if (name == "highway") return SceneKind::kHighway;
  throw std::invalid_argument("unknown scene '" + name + "' (expected urban or highway)");
}

const std::vector<Material>& materials() {
  // Albedo and LiDAR reflectance per surface kind; reflectances follow typical HDL-64 returns
  // (dark asphalt low, paint and signs high).
  static const std::vector<Material> table = {
      {{0.5f, 0.5f, 0.5f}, 0.30f},     // 0 default
      {{0.25f, 0.25f, 0.27f}, 0.12f},  // 1 asphalt
      {{0.9f, 0.9f, 0.85f}, 0.60f},    // 2 lane paint
      {{0.6f, 0.58f, 0.55f}, 0.25f},   // 3 pavement
      {{0.45f, 0.5f, 0.3f}, 0.35f},    // 4 grass / terrain
      {{0.7f, 0.55f, 0.45f}, 0.28f},   // 5 facade
      {{0.2f, 0.45f, 0.15f}, 0.40f},   // 6 leaves
      {{0.35f, 0.25f, 0.15f}, 0.30f},  // 7 bark
      {{0.55f, 0.55f, 0.6f}, 0.35f},   // 8 metal (poles, fences)
      {{0.9f, 0.9f, 0.9f}, 0.90f},     // 9 retro-reflective sign
      {{0.6f, 0.1f, 0.1f}, 0.45f},     // 10 car paint
      {{0.3f, 0.3f, 0.5f}, 0.40f},     // 11 clothing
      {{0.4f, 0.4f, 0.4f}, 0.22f},     // 12 concrete structure
  };
  return table;
}

uint8_t materialFor(uint16_t label) {
  switch (label) {
    case lbl::kRoad:
    case lbl::kParking:
      return 1;
    case lbl::kLaneMarking:
      return 2;
    case lbl::kSidewalk:
    case lbl::kOtherGround:
      return 3;
    case lbl::kTerrain:
      return 4;
    case lbl::kBuilding:
      return 5;
    case lbl::kVegetation:
      return 6;
    case lbl::kTrunk:
      return 7;
    case lbl::kPole:
    case lbl::kFence:
      return 8;
    case lbl::kTrafficSign:
      return 9;
    case lbl::kOtherStructure:
    case lbl::kOtherObject:
      return 12;
    default:
      break;
  }
  if (core::isMovable(label)) {
    const uint16_t s = core::toStatic(label);
    return (s == lbl::kPerson || s == lbl::kBicyclist) ? 11 : 10;
  }
  return 0;
}

Mesh carMesh(const Eigen::Vector3f& size, uint16_t label, uint16_t instance) {
  // Body (lower 55 %) over wheels, a narrower cabin on top; all inside the box.
  const SurfaceTag tag{label, instance, materialFor(label)};
  const float l = size.x(), w = size.y(), h = size.z();
  const float clearance = 0.22f * std::min(1.f, h / 1.5f);
  Mesh m;
  addBox(m, {0, 0, clearance}, {l, w, 0.55f * h - clearance}, 0, tag, true);
  const bool truck = core::toStatic(label) == lbl::kTruck;
  const float cabin_l = truck ? l : 0.55f * l;
  const float cabin_x = truck ? 0.f : -0.05f * l;
  addBox(m, {cabin_x, 0, 0.55f * h}, {cabin_l, 0.92f * w, 0.45f * h}, 0, tag);
  for (float sx : {-0.33f, 0.33f})
    for (float sy : {-0.42f, 0.42f})
      addBox(m, {sx * l, sy * w, 0}, {0.6f, 0.14f * w, clearance + 0.05f}, 0, tag);
  return m;
}

Mesh pedestrianMesh(const Eigen::Vector3f& size, uint16_t label, uint16_t instance) {
  const SurfaceTag tag{label, instance, materialFor(label)};
  const float h = size.z(), w = size.y(), l = size.x();
  Mesh m;
  for (float sy : {-0.22f, 0.22f})
    addBox(m, {0, sy * w, 0}, {0.5f * l, 0.3f * w, 0.47f * h}, 0, tag);
  addBox(m, {0, 0, 0.47f * h}, {0.6f * l, 0.85f * w, 0.38f * h}, 0, tag);
  addBox(m, {0, 0, 0.86f * h}, {0.35f * l, 0.35f * w, 0.14f * h}, 0, tag);
  return m;
}

Mesh cyclistMesh(const Eigen::Vector3f& size, uint16_t label, uint16_t instance) {
  const SurfaceTag tag{label, instance, materialFor(label)};
  const float l = size.x(), w = size.y(), h = size.z();
  Mesh m;
  for (float sx : {-0.32f, 0.32f}) addBox(m, {sx * l, 0, 0}, {0.36f * l, 0.08f, 0.38f * h}, 0, tag);
  addBox(m, {0, 0, 0.3f * h}, {0.7f * l, 0.1f, 0.12f * h}, 0, tag);
  addBox(m, {-0.05f * l, 0, 0.42f * h}, {0.3f * l, 0.8f * w, 0.35f * h}, 0, tag);
  addBox(m, {0, 0, 0.77f * h}, {0.2f * l, 0.4f * w, 0.23f * h}, 0, tag);
  return m;
}

Actor makeActor(uint16_t track_id, uint16_t label, Trajectory trajectory, std::mt19937_64& rng) {
  auto u = [&](float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); };
  Actor a;
  a.track_id = track_id;
  a.label = label;
  a.trajectory = std::move(trajectory);
  a.moving = a.trajectory.speed_m_s > 0;
  const uint16_t mesh_label = a.moving ? core::toMoving(label) : label;
  switch (label) {
    case lbl::kTruck:
      a.size_lwh = {u(7.f, 10.f), u(2.4f, 2.6f), u(3.0f, 3.8f)};
      a.mesh = carMesh(a.size_lwh, mesh_label, track_id);
      break;
    case lbl::kPerson:
      a.size_lwh = {u(0.5f, 0.7f), u(0.55f, 0.7f), u(1.6f, 1.9f)};
      a.mesh = pedestrianMesh(a.size_lwh, mesh_label, track_id);
      break;
    case lbl::kBicyclist:
      a.size_lwh = {u(1.7f, 1.9f), u(0.55f, 0.7f), u(1.65f, 1.85f)};
      a.mesh = cyclistMesh(a.size_lwh, mesh_label, track_id);
      break;
    default:
      a.size_lwh = {u(3.8f, 4.8f), u(1.7f, 1.95f), u(1.4f, 1.7f)};
      a.mesh = carMesh(a.size_lwh, mesh_label, track_id);
  }
  return a;
}

World makeWorld(const WorldConfig& config) {
  return config.scene == SceneKind::kUrban ? makeUrbanWorld(config) : makeHighwayWorld(config);
}

}  // namespace unilips::sim
