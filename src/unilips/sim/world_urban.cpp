// Urban scene: a Manhattan street grid around the ego route. Cross-section from a street's
// centre line: two 3.5 m lanes per direction (|o| < 7), parking (7..9.5), curb and sidewalk
// (9.5..13, 0.15 m high), then the block: buildings with gaps, fences, parks and plazas.
#include <algorithm>
#include <cmath>

#include "unilips/core/labels.hpp"
#include "unilips/sim/random.hpp"
#include "unilips/sim/street_furniture.hpp"
#include "unilips/sim/traffic.hpp"
#include "unilips/sim/world.hpp"

namespace unilips::sim {
namespace lbl = core::label;
namespace {

constexpr float kLaneW = 3.5f, kRoadHalf = 7.f, kParkHalf = 9.5f, kWalkHalf = 13.f, kCurbH = 0.15f;
// Real roads are neither flat nor level: camber and a few cm of unevenness. A perfectly flat
// road gives ring patterns that repeat from sweep to sweep and hide the ego motion.
constexpr float kCrown = 0.12f, kRoadBump = 0.03f;
constexpr double kEgoLane = 1.75;  // the ego drives the inner lane; traffic the outer (traffic.cpp)
constexpr float kParkedShare =
    0.45f;  // occupied parking slots  // the ego drives in the outer lane; traffic uses the inner

Eigen::Vector2d rightOf(const Eigen::Vector2d& d) {
  return {d.y(), -d.x()};
}

// Ego route through the grid: turn corners (intersection centres) offset into the right lane.
Path egoRoute(const WorldConfig& c, double length_needed, std::mt19937_64& rng, double& s0) {
  const double B = c.block_m;
  if (c.loop) {
    // Counter-clockwise around block (0,0): four left turns, back to the start.
    const std::vector<Eigen::Vector2d> centres = {{0, 0}, {B, 0}, {B, B}, {0, B}};
    std::vector<Eigen::Vector2d> corners;
    for (std::size_t i = 0; i < 4; ++i) {
      const Eigen::Vector2d u = (centres[i] - centres[(i + 3) % 4]).normalized();
      const Eigen::Vector2d w = (centres[(i + 1) % 4] - centres[i]).normalized();
      corners.push_back(centres[i] + kEgoLane * (rightOf(u) + rightOf(w)));
    }
    s0 = 0.25 * B;
    return Path::fromCorners(corners, 9.0, true);
  }
  std::vector<Eigen::Vector2d> centres = {{0.25 * B, 0}};
  Eigen::Vector2d heading(1, 0), at(B, 0);
  double length = 0.75 * B;
  std::uniform_real_distribution<double> u(0, 1);
  while (length < length_needed + B) {
    const double r = u(rng);
    const Eigen::Vector2d next =
        r < 0.5 ? heading
                : (r < 0.75 ? Eigen::Vector2d(-heading.y(), heading.x()) : rightOf(heading));
    if (next != heading) centres.push_back(at);
    heading = next;
    at += heading * B;
    length += B;
  }
  centres.push_back(at);
  // Offset into the right lane: endpoints by their leg, turns by both legs.
  const std::size_t n = centres.size();
  std::vector<Eigen::Vector2d> corners;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d u =
        (centres[std::max<std::size_t>(i, 1)] - centres[std::max<std::size_t>(i, 1) - 1])
            .normalized();
    const Eigen::Vector2d w =
        (centres[std::min(i + 1, n - 1)] - centres[std::min(i + 1, n - 1) - 1]).normalized();
    const bool turn = i > 0 && i + 1 < n;
    corners.push_back(centres[i] + kEgoLane * (turn ? Eigen::Vector2d(rightOf(u) + rightOf(w))
                                                    : rightOf(i == 0 ? w : u)));
  }
  s0 = 0;
  return Path::fromCorners(corners, 9.0, false);
}

// Street segment between two intersections: axis along x (axis = 0) or y (axis = 1).
void addStreetSegment(Mesh& m, int axis, float fixed, float a0, float a1, std::mt19937_64& rng,
                      InstanceCounter& ids, World& world) {
  // Road camber: the crown is kCrown above the gutter (about 2 % cross slope); it fades out
  // over 8 m towards the (flat) intersections.
  const HeightFn camber = [&, a0, a1](float x, float y) {
    const float o = std::abs((axis == 0 ? y : x) - fixed), a = axis == 0 ? x : y;
    const float fade = std::clamp(std::min(a - a0, a1 - a) / 8.f, 0.f, 1.f);
    return o < kRoadHalf ? fade * kCrown * (1.f - o / kRoadHalf) : 0.f;
  };
  // Lane paint lies on the cambered road, clear of its bumps.
  auto paint = [&](float a, float o) {
    return camber(axis == 0 ? a : fixed + o, axis == 0 ? fixed + o : a) + kRoadBump + 0.005f;
  };
  auto rect = [&](float o0, float o1, float z, float cell, float bump, SurfaceTag tag,
                  const HeightFn& h = {}) {
    if (axis == 0)
      addGroundPatch(m, a0, fixed + o0, a1, fixed + o1, z, cell, bump, tag, rng, h);
    else
      addGroundPatch(m, fixed + o0, a0, fixed + o1, a1, z, cell, bump, tag, rng, h);
  };
  auto at = [&](float a, float o, float z = 0) {
    return axis == 0 ? Eigen::Vector3f(a, fixed + o, z) : Eigen::Vector3f(fixed + o, a, z);
  };
  const float yaw_axis = axis == 0 ? 0.f : static_cast<float>(M_PI / 2);
  rect(-kRoadHalf, kRoadHalf, 0, 1.0f, kRoadBump, surfaceTag(lbl::kRoad), camber);
  const float walk0 = axis == 0 ? a0 : a0 + (kWalkHalf - kParkHalf);
  const float walk1 = axis == 0 ? a1 : a1 - (kWalkHalf - kParkHalf);
  for (float side : {-1.f, 1.f}) {
    rect(side < 0 ? -kParkHalf : kRoadHalf, side < 0 ? -kRoadHalf : kParkHalf, 0, 1.25f, 0.01f,
         surfaceTag(lbl::kParking));
    if (axis == 0)
      addGroundPatch(m, walk0, fixed + (side < 0 ? -kWalkHalf : kParkHalf), walk1,
                     fixed + (side < 0 ? -kParkHalf : kWalkHalf), kCurbH, 1.5f, 0.01f,
                     surfaceTag(lbl::kSidewalk), rng);
    else
      addGroundPatch(m, fixed + (side < 0 ? -kWalkHalf : kParkHalf), walk0,
                     fixed + (side < 0 ? -kParkHalf : kWalkHalf), walk1, kCurbH, 1.5f, 0.01f,
                     surfaceTag(lbl::kSidewalk), rng);
    // Curb face.
    addQuad(m, at(a0, side * kParkHalf), at(a1, side * kParkHalf), at(a1, side * kParkHalf, kCurbH),
            at(a0, side * kParkHalf, kCurbH), surfaceTag(lbl::kSidewalk));
    // Lane divider, dashed 3 m every 9 m; centre line solid.
    for (float a = a0 + 2; a + 3 < a1; a += 9)
      addQuad(m, at(a, side * kLaneW - 0.06f, paint(a, side * kLaneW)),
              at(a + 3, side * kLaneW - 0.06f, paint(a + 3, side * kLaneW)),
              at(a + 3, side * kLaneW + 0.06f, paint(a + 3, side * kLaneW)),
              at(a, side * kLaneW + 0.06f, paint(a, side * kLaneW)), surfaceTag(lbl::kLaneMarking));
    // Parked cars along the parking lane, dense as along a real curb.
    for (float a = a0 + 6; a + 5 < a1; a += uniformIn(rng, 5.6f, 7.0f)) {
      if (uniformIn(rng, 0, 1) > kParkedShare) continue;
      const uint16_t id = ids.take();
      Trajectory parked;
      parked.path =
          Path::line(at(a, side * 8.25f).head<2>().cast<double>(),
                     yaw_axis + (side > 0 ? M_PI : 0) + uniformIn(rng, -0.05f, 0.05f), 1.0);
      parked.speed_m_s = 0;
      Actor car =
          makeActor(id, uniformIn(rng, 0, 1) < 0.06f ? lbl::kTruck : lbl::kCar, parked, rng);
      if (car.label == lbl::kTruck) car.size_lwh = {5.5f, 2.1f, 2.4f};  // delivery van
      Mesh body = car.label == lbl::kTruck ? carMesh(car.size_lwh, car.label, id) : car.mesh;
      const Eigen::Isometry3f T = car.trajectory.pose(0).cast<float>();
      for (auto& v : body.vertices) v = T * v;
      m.append(body);
      car.mesh = Mesh{};
      world.actors.push_back(std::move(car));
    }
    // Sidewalk furniture on the outer strip (pedestrians walk at 9.9..10.9).
    for (float a = a0 + uniformIn(rng, 2, 8); a < a1 - 2; a += uniformIn(rng, 8, 14))
      if (uniformIn(rng, 0, 1) < 0.7f)
        addTree(m, at(a, side * 12.3f, kCurbH), uniformIn(rng, 0.8f, 1.2f), rng);
    for (float a = a0 + 4; a < a1 - 2; a += 30)
      addStreetLight(m, at(a + 1.5f, side * 12.6f, kCurbH),
                     yaw_axis + (side > 0 ? -M_PI / 2 : M_PI / 2));
    if (uniformIn(rng, 0, 1) < 0.6f)
      addTrafficSign(m, at(side > 0 ? a0 + 2.5f : a1 - 2.5f, side * 12.7f, kCurbH),
                     yaw_axis + (side > 0 ? 0.f : static_cast<float>(M_PI)), rng);
    if (uniformIn(rng, 0, 1) < 0.5f)
      addBin(m, at(uniformIn(rng, a0 + 5, a1 - 5), side * 12.6f, kCurbH), rng);
    if (uniformIn(rng, 0, 1) < 0.15f)
      addShelter(m, at((a0 + a1) / 2, side * 12.2f, kCurbH), yaw_axis);
  }
  // Centre line in 2 m pieces following the crown.
  for (float a = a0; a < a1 - 0.1f; a += 2.f) {
    const float b = std::min(a + 2.f, a1);
    addQuad(m, at(a, -0.08f, paint(a, 0)), at(b, -0.08f, paint(b, 0)), at(b, 0.08f, paint(b, 0)),
            at(a, 0.08f, paint(a, 0)), surfaceTag(lbl::kLaneMarking));
  }
}

// Block interior [x0,x1]x[y0,y1]: built-up, park or plaza.
void addBlock(Mesh& m, float x0, float y0, float x1, float y1, std::mt19937_64& rng) {
  const float kind = uniformIn(rng, 0, 1);
  const bool plaza = kind > 0.9f, park = kind > 0.72f && !plaza;
  addGroundPatch(m, x0, y0, x1, y1, kCurbH, 2.0f, plaza ? 0.01f : 0.05f,
                 surfaceTag(plaza ? lbl::kOtherGround : lbl::kTerrain), rng);
  if (park || plaza) {
    const int n = static_cast<int>((x1 - x0) * (y1 - y0) / (plaza ? 300.f : 90.f));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3f p(uniformIn(rng, x0 + 3, x1 - 3), uniformIn(rng, y0 + 3, y1 - 3),
                              kCurbH);
      if (uniformIn(rng, 0, 1) < 0.6f)
        addTree(m, p, uniformIn(rng, 0.9f, 1.5f), rng);
      else
        addBush(m, p, uniformIn(rng, 0.6f, 1.5f), rng);
    }
    if (plaza) addShelter(m, {(x0 + x1) / 2, (y0 + y1) / 2, kCurbH}, 0);
    if (park)
      addFence(m, {x0 + 0.5f, y0 + 0.5f, kCurbH}, {x1 - 0.5f, y0 + 0.5f, kCurbH}, 1.1f, true);
    return;
  }
  // Buildings along the four edges, facing the street.
  const Eigen::Vector2f corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  const float max_depth = std::min(22.f, 0.45f * std::min(x1 - x0, y1 - y0));
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2f a = corners[e], b = corners[(e + 1) % 4];
    const Eigen::Vector2f d = (b - a).normalized(), in(-d.y(), d.x());
    const float len = (b - a).norm(), yaw = std::atan2(d.y(), d.x());
    for (float s = uniformIn(rng, 0, 4); s < len - 6;) {
      const float w = std::min(uniformIn(rng, 8, 26), len - s),
                  depth = uniformIn(rng, 10, max_depth);
      const float setback = uniformIn(rng, 1.f, 9.f);  // front yards
      const Eigen::Vector2f c = a + d * (s + w / 2) + in * (setback + depth / 2);
      addBuilding(m, {c.x(), c.y(), kCurbH}, {w, depth, uniformIn(rng, 6, 22)}, yaw);
      s += w;
      const float gap = uniformIn(rng, 1.5f, 7.f);
      const Eigen::Vector2f g0 = a + d * s + in * 0.4f,
                            g1 = a + d * std::min(s + gap, len) + in * 0.4f;
      if (uniformIn(rng, 0, 1) < 0.5f)
        addFence(m, {g0.x(), g0.y(), kCurbH}, {g1.x(), g1.y(), kCurbH}, uniformIn(rng, 1.2f, 2.f),
                 false);
      else if (gap > 2.5f)
        addBush(m, {(g0.x() + g1.x()) / 2, (g0.y() + g1.y()) / 2, kCurbH}, 1.0f, rng);
      s += gap;
    }
  }
}

}  // namespace

World makeUrbanWorld(const WorldConfig& c) {
  std::mt19937_64 rng(c.seed * 7919 + 17);
  World world;
  world.scene = SceneKind::kUrban;
  const double speed = c.ego_speed_m_s > 0 ? c.ego_speed_m_s : 9.0;
  double s0 = 0;
  world.ego.path = egoRoute(c, speed * c.duration_s + 30, rng, s0);
  world.ego.s0_m = s0;
  world.ego.speed_m_s = speed;
  world.ego.speed_wave_m_s = 0.12 * speed;
  world.ego.z_m = kEgoBodyHeight;
  world.ego.sway_rad = 0.008;              // body roll / pitch, rad
  if (c.ego_max_lateral_accel_m_s2 > 0) {  // slow down for the turns
    world.ego.max_lateral_accel_m_s2 = c.ego_max_lateral_accel_m_s2;
    world.ego.planSpeed(c.duration_s + 1.0);
  }

  // Region of interest: every grid element within roi_m of the driven part of the route.
  std::vector<Eigen::Vector2d> route;
  for (double t = 0; t <= c.duration_s + 1e-9; t += 0.25)
    route.push_back(world.ego.path.at(world.ego.arcLength(t)).xy);
  auto near = [&](double x, double y, double extra) {
    for (const auto& p : route)
      if ((p - Eigen::Vector2d(x, y)).norm() < c.roi_m + extra) return true;
    return false;
  };
  const double B = c.block_m;
  int lo_i = 0, hi_i = 0, lo_j = 0, hi_j = 0;
  for (const auto& p : route) {
    lo_i = std::min(lo_i, static_cast<int>(std::floor((p.x() - c.roi_m) / B)));
    hi_i = std::max(hi_i, static_cast<int>(std::ceil((p.x() + c.roi_m) / B)));
    lo_j = std::min(lo_j, static_cast<int>(std::floor((p.y() - c.roi_m) / B)));
    hi_j = std::max(hi_j, static_cast<int>(std::ceil((p.y() + c.roi_m) / B)));
  }
  InstanceCounter ids;
  Mesh& m = world.static_mesh;
  const float half = static_cast<float>(B / 2);
  for (int i = lo_i; i <= hi_i; ++i)
    for (int j = lo_j; j <= hi_j; ++j) {
      const float X = static_cast<float>(i * B), Y = static_cast<float>(j * B);
      if (near(X, Y, B)) {  // intersection
        addGroundPatch(m, X - kParkHalf, Y - kParkHalf, X + kParkHalf, Y + kParkHalf, 0, 1.0f,
                       0.01f, surfaceTag(lbl::kRoad), rng);
      }
      if (near(X + half, Y, half))
        addStreetSegment(m, 0, Y, X + kParkHalf, X + B - kParkHalf, rng, ids, world);
      if (near(X, Y + half, half))
        addStreetSegment(m, 1, X, Y + kParkHalf, Y + B - kParkHalf, rng, ids, world);
      if (near(X + half, Y + half, half))
        addBlock(m, X + kWalkHalf, Y + kWalkHalf, X + static_cast<float>(B) - kWalkHalf,
                 Y + static_cast<float>(B) - kWalkHalf, rng);
    }
  addUrbanTraffic(world, c, lo_i, hi_i, lo_j, hi_j, ids, rng);
  return world;
}

}  // namespace unilips::sim
