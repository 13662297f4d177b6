#pragma once
// A small simulated world shared by the simulator tests (built once per test binary).
#include "unilips/sim/ground_truth.hpp"
#include "unilips/sim/lidar.hpp"
#include "unilips/sim/raycaster.hpp"
#include "unilips/sim/simulator.hpp"

namespace unilips::sim::testing {

struct SimFixture {
  SimConfig config;
  World world;
  LidarConfig lidar;
  std::unique_ptr<RayCaster> caster;
  Eigen::Isometry3d T_body_lidar;

  static SimFixture& get() {
    static SimFixture f;
    return f;
  }
  // Sweep i of the default urban drive.
  Sweep sweep(int i) {
    return simulateSweep(world, *caster, lidar, T_body_lidar, i / lidar.rate_hz,
                         static_cast<uint64_t>(1000 + i));
  }
  Eigen::Isometry3d T_world_lidar(double t) const { return world.ego.pose(t) * T_body_lidar; }

 private:
  SimFixture() {
    config.frames = 30;
    world = worldFor(config);
    lidar = lidarPreset(config.lidar);
    caster = std::make_unique<RayCaster>(world);
    T_body_lidar = rigTveloImu().inverse();
  }
};

}  // namespace unilips::sim::testing
