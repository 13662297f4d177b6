#pragma once
// Roadside objects shared by the scene builders. Positions in the world frame (m), z = ground.
#include <Eigen/Core>
#include <random>

#include "unilips/sim/mesh.hpp"

namespace unilips::sim {

// Per-scene running instance counter: every object with an identity gets a new id.
struct InstanceCounter {
  uint16_t next = 1;
  uint16_t take() { return next++; }
};

void addTree(Mesh& m, const Eigen::Vector3f& base, float scale, std::mt19937_64& rng);
void addBush(Mesh& m, const Eigen::Vector3f& base, float radius_m, std::mt19937_64& rng);
void addStreetLight(Mesh& m, const Eigen::Vector3f& base, float yaw_rad);
// A sign plate on a pole; yaw is the direction the plate faces.
void addTrafficSign(Mesh& m, const Eigen::Vector3f& base, float yaw_rad, std::mt19937_64& rng);
// Straight fence (or guard rail) from a to b, height h; posts every 2.5 m, open rails between.
void addFence(Mesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float height_m,
              bool open);
// Building: a box with a slightly recessed ground floor; labelled building.
void addBuilding(Mesh& m, const Eigen::Vector3f& base, const Eigen::Vector3f& size_lwh,
                 float yaw_rad);
// Bus shelter or kiosk (other-structure) and bins/boxes (other-object).
void addShelter(Mesh& m, const Eigen::Vector3f& base, float yaw_rad);
void addBin(Mesh& m, const Eigen::Vector3f& base, std::mt19937_64& rng);

}  // namespace unilips::sim
