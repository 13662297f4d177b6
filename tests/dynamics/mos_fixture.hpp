#pragma once
// A short simulated urban drive for the MOS tests, built once per test binary: deskewed scans
// (exactly, with the ground-truth poses at each point's time), their ground-truth poses at the
// sweep middle, and the per-point labels.
#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <vector>

#include "unilips/core/labels.hpp"
#include "unilips/core/point_cloud.hpp"
#include "unilips/sim/ground_truth.hpp"
#include "unilips/sim/lidar.hpp"
#include "unilips/sim/raycaster.hpp"
#include "unilips/sim/simulator.hpp"

namespace unilips::dynamics::testing {

struct MosFixture {
  static constexpr int kFrames = 15;
  sim::World world;
  std::vector<core::PointCloud> scans;  // deskewed to the sweep middle, sensor frame
  std::vector<std::vector<uint32_t>> labels;
  std::vector<Eigen::Isometry3d> poses;   // T_world_lidar at the sweep middle
  std::map<uint16_t, bool> actor_moving;  // track id -> moving

  // The drive of a world seed and traffic density, built once.
  static MosFixture& get(uint64_t seed, double traffic_density) {
    static std::map<std::pair<uint64_t, double>, std::unique_ptr<MosFixture>> cache;
    auto& f = cache[{seed, traffic_density}];
    if (!f) f.reset(new MosFixture(seed, traffic_density));
    return *f;
  }
  std::vector<const core::PointCloud*> scanPtrs() const {
    std::vector<const core::PointCloud*> out;
    for (const auto& s : scans) out.push_back(&s);
    return out;
  }

 private:
  MosFixture(uint64_t seed, double traffic_density) {
    sim::SimConfig config;
    config.frames = kFrames;
    config.world.seed = seed;
    config.world.traffic_density = traffic_density;
    world = sim::worldFor(config);
    for (const auto& a : world.actors) actor_moving[a.track_id] = a.moving;
    const sim::LidarConfig lidar = sim::lidarPreset(config.lidar);
    sim::RayCaster caster(world);
    const Eigen::Isometry3d T_body_lidar = sim::rigTveloImu().inverse();
    auto T_world_lidar = [&](double t) { return world.ego.pose(t) * T_body_lidar; };
    for (int i = 0; i < kFrames; ++i) {
      const double t0 = i / lidar.rate_hz, t_mid = t0 + 0.5 / lidar.rate_hz;
      sim::Sweep s = sim::simulateSweep(world, caster, lidar, T_body_lidar, t0,
                                        static_cast<uint64_t>(1000 + i));
      const Eigen::Isometry3d T_mid = T_world_lidar(t_mid);
      const Eigen::Isometry3d T_mid_inv = T_mid.inverse();
      // Exact deskew: p_mid = T_world(t_mid)^-1 * T_world(t_point) * p (columns share a time).
      float last_t = -1.f;
      Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
      for (std::size_t j = 0; j < s.cloud.size(); ++j) {
        if (s.cloud.time_s[j] != last_t) {
          last_t = s.cloud.time_s[j];
          T = (T_mid_inv * T_world_lidar(t0 + last_t)).cast<float>();
        }
        s.cloud.xyz[j] = T * s.cloud.xyz[j];
      }
      scans.push_back(std::move(s.cloud));
      labels.push_back(std::move(s.labels));
      poses.push_back(T_mid);
    }
  }
};

}  // namespace unilips::dynamics::testing
