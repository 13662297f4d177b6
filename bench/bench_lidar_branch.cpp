// The LiDAR branch of `unilips run` (f_pose odometry and f_mos) on one drive, timed as the run
// reports it (odometry_s, mos_s), next to the two steps one after the other (runOdometry, then
// runMos). The drive: $UNILIPS_BENCH_DRIVE, else 100 simulated urban frames made once.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/pipeline/run.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;

namespace {

std::filesystem::path drive() {
  static const std::filesystem::path dir = [] {
    if (const char* d = std::getenv("UNILIPS_BENCH_DRIVE")) return std::filesystem::path(d);
    const auto d = std::filesystem::temp_directory_path() / "unilips_bench_lidar_branch_sim";
    sim::SimConfig c;
    c.frames = 100;
    c.camera = false;
    c.overwrite = true;
    sim::simulate(c, d);
    return d;
  }();
  return dir;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// As `unilips run` calls it (its default settings); the scans handed over are dropped.
static void BM_LidarBranch(benchmark::State& state) {
  const auto seq = io::openSequence(drive());
  const pipeline::LidarBranchConfig config = pipeline::RunConfig{}.lidar;
  double odometry_s = 0, mos_s = 0;
  for (auto _ : state) {
    const auto r = pipeline::runLidarBranch(*seq, config, {}, false,
                                            [](std::size_t, const std::vector<Eigen::Vector3f>& p) {
                                              benchmark::DoNotOptimize(p.data());
                                            });
    odometry_s += r.odometry_s;
    mos_s += r.mos_s;
  }
  state.counters["odometry_s"] = odometry_s / static_cast<double>(state.iterations());
  state.counters["mos_s"] = mos_s / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LidarBranch)->Unit(benchmark::kMillisecond)->Iterations(3);

// The two steps one after the other, each on its own.
static void BM_OdometryThenMos(benchmark::State& state) {
  const auto seq = io::openSequence(drive());
  const pipeline::LidarBranchConfig config = pipeline::RunConfig{}.lidar;
  double odometry_s = 0, mos_s = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    const auto poses = pipeline::runOdometry(*seq, config);
    odometry_s += secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(pipeline::runMos(*seq, poses, config.mos));
    mos_s += secondsSince(t0);
  }
  state.counters["odometry_s"] = odometry_s / static_cast<double>(state.iterations());
  state.counters["mos_s"] = mos_s / static_cast<double>(state.iterations());
}
BENCHMARK(BM_OdometryThenMos)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
