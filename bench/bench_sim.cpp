// The simulator: a whole `unilips simulate` run with the defaults (100 urban frames, hdl64,
// camera, IMU) written to a temporary folder, and its two hot stages alone: one LiDAR sweep
// and one camera render. The sweep and the render run under TBB, which uses every core the
// machine has by default (set no task_scheduler limit here); the figures depend on nproc.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "unilips/sim/camera_render.hpp"
#include "unilips/sim/ground_truth.hpp"
#include "unilips/sim/lidar.hpp"
#include "unilips/sim/raycaster.hpp"
#include "unilips/sim/simulator.hpp"

namespace {

namespace fs = std::filesystem;
namespace sim = unilips::sim;

void BM_Simulate100UrbanFrames(benchmark::State& state) {
  const sim::SimConfig config;  // defaults: urban, 100 frames, hdl64, camera, IMU
  const fs::path out =
      fs::temp_directory_path() / ("unilips_bench_sim_" + std::to_string(::getpid()));
  double points = 0;
  for (auto _ : state) {
    fs::remove_all(out);
    const sim::SimSummary s = sim::simulate(config, out);
    points = s.mean_points_per_scan;
    state.PauseTiming();
    fs::remove_all(out);
    state.ResumeTiming();
  }
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()) * config.frames, benchmark::Counter::kIsRate);
  state.counters["points/scan"] = points;
}
BENCHMARK(BM_Simulate100UrbanFrames)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The world, LiDAR and caster of the default drive, built once (as tests/sim/sim_fixture.hpp).
struct Scene {
  sim::SimConfig config;
  sim::World world;
  sim::LidarConfig lidar;
  std::unique_ptr<sim::RayCaster> caster;
  Eigen::Isometry3d T_body_lidar;

  static Scene& get() {
    static Scene s;
    return s;
  }

 private:
  Scene() {
    world = sim::worldFor(config);
    lidar = sim::lidarPreset(config.lidar);
    caster = std::make_unique<sim::RayCaster>(world);
    T_body_lidar = sim::rigTveloImu().inverse();
  }
};

void BM_SimulateSweep(benchmark::State& state) {
  Scene& s = Scene::get();
  const int frame = 20;
  std::size_t points = 0;
  for (auto _ : state) {
    const sim::Sweep sweep = sim::simulateSweep(s.world, *s.caster, s.lidar, s.T_body_lidar,
                                                frame / s.lidar.rate_hz, 1000 + frame);
    benchmark::DoNotOptimize(sweep.cloud.xyz.data());
    points = sweep.cloud.size();
  }
  const int64_t rays = int64_t(s.lidar.columns) * int64_t(s.lidar.elevations_deg.size());
  state.SetItemsProcessed(state.iterations() * rays);
  state.counters["rays/sweep"] = double(rays);
  state.counters["points/sweep"] = double(points);
}
BENCHMARK(BM_SimulateSweep)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderCamera(benchmark::State& state) {
  Scene& s = Scene::get();
  const unilips::core::Camera cam = sim::rigCamera();  // 1242 x 375, KITTI image_02
  const double tc = 2.05 + s.config.camera_lag_s;
  s.caster->setTime(tc);
  const Eigen::Isometry3d T_world_cam =
      s.world.ego.pose(tc) * s.T_body_lidar * cam.T_cam_lidar.inverse();
  for (auto _ : state) {
    const sim::CameraImages img =
        sim::renderCamera(*s.caster, cam, T_world_cam, s.lidar.max_range_m);
    benchmark::DoNotOptimize(img.rgb.data);
  }
  const int64_t pixels = int64_t(cam.width) * cam.height;
  state.SetItemsProcessed(state.iterations() * pixels);
  state.counters["pixels"] = double(pixels);
}
BENCHMARK(BM_RenderCamera)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
