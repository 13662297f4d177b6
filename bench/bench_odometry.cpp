// f_pose throughput on the real KITTI raw drive 0013 (40 frames), scan reading included, and
// the cost of its steps on one frame.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "unilips/core/se3.hpp"
#include "unilips/core/voxel_hash_map.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/odometry/deskew.hpp"
#include "unilips/odometry/odometry.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;

namespace {
const std::filesystem::path kDrive =
    std::filesystem::path(UNILIPS_DATA_DIR) / "kitti_raw/2011_09_26/2011_09_26_drive_0013_sync";

odometry::FrameInput inputFor(const io::Sequence& seq, std::size_t i, const core::PointCloud& c) {
  odometry::FrameInput in = pipeline::frameTiming(seq, i);
  in.cloud = &c;
  return in;
}
}  // namespace

static void BM_OdometryKitti40Frames(benchmark::State& state) {
  const auto seq = io::openSequence(kDrive);
  double iterations = 0, correspondences = 0;
  for (auto _ : state) {
    odometry::Odometry odo;
    for (std::size_t i = 0; i < seq->numFrames(); ++i) {
      const core::PointCloud cloud = seq->scan(i);
      const auto r = odo.registerFrame(inputFor(*seq, i, cloud));
      iterations += r.iterations;
      correspondences += static_cast<double>(r.correspondences);
    }
  }
  const double frames = static_cast<double>(seq->numFrames() * state.iterations());
  state.counters["icp_iterations"] = iterations / frames;
  state.counters["correspondences"] = correspondences / frames;
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(seq->numFrames() * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OdometryKitti40Frames)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// 100 simulated urban frames (LiDAR only), simulated once before timing.
static void BM_OdometrySim100Frames(benchmark::State& state) {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / "unilips_bench_odometry_sim";
    sim::SimConfig c;
    c.frames = 100;
    c.camera = false;
    c.overwrite = true;
    sim::simulate(c, d);
    return d;
  }();
  const auto seq = io::openSequence(dir);
  for (auto _ : state) {
    odometry::Odometry odo;
    for (std::size_t i = 0; i < seq->numFrames(); ++i) {
      const core::PointCloud cloud = seq->scan(i);
      benchmark::DoNotOptimize(odo.registerFrame(inputFor(*seq, i, cloud)));
    }
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(seq->numFrames() * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OdometrySim100Frames)->Unit(benchmark::kMillisecond)->MinTime(3.0);

static void BM_ReadScan(benchmark::State& state) {
  const auto seq = io::openSequence(kDrive);
  for (auto _ : state) benchmark::DoNotOptimize(seq->scan(5));
}
BENCHMARK(BM_ReadScan)->Unit(benchmark::kMillisecond);

static void BM_Deskew(benchmark::State& state) {
  const auto seq = io::openSequence(kDrive);
  const core::PointCloud cloud = seq->scan(5);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.translation().x() = 1.0;
  for (auto _ : state) benchmark::DoNotOptimize(odometry::deskew(cloud, delta, 0.1, 0.05));
}
BENCHMARK(BM_Deskew)->Unit(benchmark::kMillisecond);

// The same scan while the sensor turns (0.05 rad and 1 m a sweep, a city corner at 10 m/s).
static void BM_DeskewTurning(benchmark::State& state) {
  const auto seq = io::openSequence(kDrive);
  const core::PointCloud cloud = seq->scan(5);
  core::Vector6d xi;
  xi << 1.0, 0.0, 0.0, 0.0, 0.0, 0.05;
  const Eigen::Isometry3d delta = core::expSE3(xi);
  for (auto _ : state) benchmark::DoNotOptimize(odometry::deskew(cloud, delta, 0.1, 0.05));
}
BENCHMARK(BM_DeskewTurning)->Unit(benchmark::kMillisecond);

static void BM_VoxelDownsample(benchmark::State& state) {
  const auto seq = io::openSequence(kDrive);
  const core::PointCloud cloud = seq->scan(5);
  for (auto _ : state) benchmark::DoNotOptimize(core::voxelDownsample(cloud.xyz, 0.5));
}
BENCHMARK(BM_VoxelDownsample)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
