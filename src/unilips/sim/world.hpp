#pragma once
// The procedural driving world: a static triangle mesh with a label, instance and material per
// triangle, parked vehicles inside it, moving actors with their own meshes and trajectories,
// and the ego vehicle's trajectory.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "unilips/sim/mesh.hpp"
#include "unilips/sim/path.hpp"

namespace unilips::sim {

enum class SceneKind { kUrban, kHighway };
SceneKind parseScene(const std::string& name);  // "urban" | "highway"

struct Material {
  Eigen::Vector3f rgb;  // albedo 0..1
  float reflectivity;   // LiDAR reflectance 0..1
};
// Material table; index 0 is the default. materialFor(label) picks the usual one for a class.
const std::vector<Material>& materials();
uint8_t materialFor(uint16_t label);
// The tag of a surface of class `label` with its usual material.
inline SurfaceTag surfaceTag(uint16_t label, uint16_t instance = 0) {
  return {label, instance, materialFor(label)};
}

struct WorldConfig {
  SceneKind scene = SceneKind::kUrban;
  uint64_t seed = 1;
  double duration_s = 10;      // how long the ego drives (actors are placed for this span)
  bool loop = false;           // urban: drive around one block back to the start
  double ego_speed_m_s = 0;    // 0 = scene default (urban 9, highway 25)
  double block_m = 80;         // urban: street grid pitch
  double traffic_density = 1;  // scales the number of moving actors
  double roi_m = 150;          // static world is built within this distance of the ego route
  // The ego slows for curves so its lateral acceleration stays below this (m/s^2); 0 keeps the
  // speed constant through them (physically too fast in urban turns, but short loops).
  double ego_max_lateral_accel_m_s2 = 3.0;
};

// Height of the ego body (IMU) origin above the road, m (KITTI: IMU 0.93 m, LiDAR 1.73 m).
inline constexpr double kEgoBodyHeight = 0.93;

// A box-shaped actor: a car, truck, cyclist or pedestrian. Its mesh is in its body frame (x
// forward, origin at the centre of the box bottom); the box is its ground-truth extent.
struct Actor {
  uint16_t track_id = 0;  // instance id, unique in the world
  uint16_t label = 0;     // static class (car, truck, bicyclist, person)
  bool moving = true;     // false for parked vehicles (kept in the static mesh)
  Eigen::Vector3f size_lwh = Eigen::Vector3f::Ones();  // m
  Mesh mesh;                                           // body frame; empty for parked vehicles
  Trajectory trajectory;                               // parked: speed 0
};

struct World {
  SceneKind scene = SceneKind::kUrban;
  Mesh static_mesh;           // everything that never moves, parked vehicles included
  std::vector<Actor> actors;  // moving actors and parked vehicles (for their boxes)
  Trajectory ego;             // T_world_body of the ego vehicle (IMU frame)
};

World makeWorld(const WorldConfig& config);

// Builders used by makeWorld, one per scene kind (world_urban.cpp, world_highway.cpp).
World makeUrbanWorld(const WorldConfig& config);
World makeHighwayWorld(const WorldConfig& config);
// Actor bodies (actors.cpp).
Mesh carMesh(const Eigen::Vector3f& size_lwh, uint16_t label, uint16_t instance);
Mesh pedestrianMesh(const Eigen::Vector3f& size_lwh, uint16_t label, uint16_t instance);
Mesh cyclistMesh(const Eigen::Vector3f& size_lwh, uint16_t label, uint16_t instance);
Actor makeActor(uint16_t track_id, uint16_t label, Trajectory trajectory, std::mt19937_64& rng);

}  // namespace unilips::sim
