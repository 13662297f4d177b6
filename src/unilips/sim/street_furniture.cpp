#include "unilips/sim/street_furniture.hpp"

#include <cmath>

#include "unilips/core/labels.hpp"
#include "unilips/sim/random.hpp"
#include "unilips/sim/world.hpp"

namespace unilips::sim {
namespace lbl = core::label;
namespace {}  // namespace

void addTree(Mesh& m, const Eigen::Vector3f& base, float scale, std::mt19937_64& rng) {
  const float trunk_h = scale * uniformIn(rng, 2.2f, 3.2f);
  addCylinder(m, base, scale * uniformIn(rng, 0.12f, 0.22f), trunk_h + 0.8f * scale, 8,
              surfaceTag(lbl::kTrunk));
  const float r = scale * uniformIn(rng, 1.8f, 2.8f);
  const Eigen::Vector3f radii(r, r, r * uniformIn(rng, 0.8f, 1.1f));
  // About 25 leaves per cubic metre of crown: dense enough to look solid from afar, porous
  // enough for part of the beams to pass and hit what stands behind.
  const int leaves = static_cast<int>(25.f * 4.19f * radii.prod() / 3.f);
  addFoliage(m, base + Eigen::Vector3f(0, 0, trunk_h + radii.z()), radii, leaves, 0.35f,
             surfaceTag(lbl::kVegetation), rng);
}

void addBush(Mesh& m, const Eigen::Vector3f& base, float radius_m, std::mt19937_64& rng) {
  const Eigen::Vector3f radii(radius_m, radius_m, 0.6f * radius_m);
  const int leaves = static_cast<int>(40.f * 4.19f * radii.prod() / 3.f);
  addFoliage(m, base + Eigen::Vector3f(0, 0, radii.z()), radii, leaves, 0.3f,
             surfaceTag(lbl::kVegetation), rng);
}

void addStreetLight(Mesh& m, const Eigen::Vector3f& base, float yaw_rad) {
  addCylinder(m, base, 0.09f, 7.0f, 6, surfaceTag(lbl::kPole));
  const Eigen::Vector3f arm =
      base + Eigen::Vector3f(std::cos(yaw_rad), std::sin(yaw_rad), 0) * 0.9f;
  addBox(m, arm + Eigen::Vector3f(0, 0, 6.9f), {1.8f, 0.12f, 0.1f}, yaw_rad,
         surfaceTag(lbl::kPole));
}

void addTrafficSign(Mesh& m, const Eigen::Vector3f& base, float yaw_rad, std::mt19937_64& rng) {
  const float h = uniformIn(rng, 2.0f, 2.6f);
  addCylinder(m, base, 0.04f, h, 6, surfaceTag(lbl::kPole));
  const float side = uniformIn(rng, 0.55f, 0.8f);
  // Plate: thin box whose normal points along yaw, just in front of the pole.
  const Eigen::Vector3f off = Eigen::Vector3f(std::cos(yaw_rad), std::sin(yaw_rad), 0) * 0.06f;
  addBox(m, base + off + Eigen::Vector3f(0, 0, h), {0.03f, side, side}, yaw_rad,
         surfaceTag(lbl::kTrafficSign));
}

void addFence(Mesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float height_m,
              bool open) {
  const Eigen::Vector3f d = b - a;
  const float len = d.head<2>().norm();
  if (len < 0.5f) return;
  const float yaw = std::atan2(d.y(), d.x());
  const SurfaceTag tag = surfaceTag(lbl::kFence);
  const int posts = static_cast<int>(len / 2.5f) + 1;
  for (int k = 0; k <= posts; ++k)
    addBox(m, a + d * (static_cast<float>(k) / posts), {0.08f, 0.08f, height_m}, yaw, tag);
  if (open) {  // rails (guard rail or railing): two horizontal bands
    for (float z : {0.35f * height_m, 0.85f * height_m})
      addBox(m, (a + b) / 2 + Eigen::Vector3f(0, 0, z), {len, 0.04f, 0.15f * height_m}, yaw, tag);
  } else {
    addBox(m, (a + b) / 2, {len, 0.04f, height_m}, yaw, tag);
  }
}

void addBuilding(Mesh& m, const Eigen::Vector3f& base, const Eigen::Vector3f& size_lwh,
                 float yaw_rad) {
  const SurfaceTag tag = surfaceTag(lbl::kBuilding);
  const float l = size_lwh.x(), w = size_lwh.y(), h = size_lwh.z();
  addBox(m, base, {l - 0.3f, w - 0.3f, 3.2f}, yaw_rad, tag);
  addBox(m, base + Eigen::Vector3f(0, 0, 3.2f), {l, w, h - 3.2f}, yaw_rad, tag, true);
  // Facade relief: pilasters every 3-5 m and a ledge above the ground floor, as real facades
  // have (perfectly flat walls would leave registration nothing to hold on to along a street).
  const float c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  auto local = [&](float lx, float ly, float z) -> Eigen::Vector3f {
    return base + Eigen::Vector3f(c * lx - s * ly, s * lx + c * ly, z);
  };
  const uint32_t seed = static_cast<uint32_t>(std::abs(base.x() * 131.f + base.y() * 71.f));
  const float spacing = 3.f + static_cast<float>(seed % 200) / 100.f;
  for (int face = 0; face < 4; ++face) {
    const bool along_x = face < 2;
    const float len = along_x ? l : w, off = (along_x ? w : l) / 2 + 0.15f;
    const float sign = face % 2 == 0 ? 1.f : -1.f;
    for (float a = -len / 2 + 0.3f; a <= len / 2 - 0.3f; a += spacing) {
      const Eigen::Vector3f p = along_x ? local(a, sign * off, 0) : local(sign * off, a, 0);
      addBox(m, p, {0.5f, 0.5f, h}, yaw_rad, tag);
    }
    const Eigen::Vector3f mid = along_x ? local(0, sign * off, 3.2f) : local(sign * off, 0, 3.2f);
    addBox(m, mid, along_x ? Eigen::Vector3f(len, 0.3f, 0.35f) : Eigen::Vector3f(0.3f, len, 0.35f),
           yaw_rad, tag);
  }
}

void addShelter(Mesh& m, const Eigen::Vector3f& base, float yaw_rad) {
  const SurfaceTag tag = surfaceTag(lbl::kOtherStructure);
  const float c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  for (float lx : {-1.4f, 1.4f})
    addBox(m, base + Eigen::Vector3f(c * lx, s * lx, 0), {0.1f, 1.4f, 2.4f}, yaw_rad, tag);
  addBox(m, base + Eigen::Vector3f(s * 0.65f, -c * 0.65f, 0), {2.9f, 0.05f, 2.2f}, yaw_rad, tag);
  addBox(m, base + Eigen::Vector3f(0, 0, 2.4f), {3.0f, 1.5f, 0.1f}, yaw_rad, tag, true);
}

void addBin(Mesh& m, const Eigen::Vector3f& base, std::mt19937_64& rng) {
  addBox(m, base,
         {uniformIn(rng, 0.5f, 0.9f), uniformIn(rng, 0.5f, 0.8f), uniformIn(rng, 0.8f, 1.3f)},
         uniformIn(rng, 0.f, 3.14f), surfaceTag(lbl::kOtherObject));
}

}  // namespace unilips::sim
