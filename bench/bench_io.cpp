// Reading the 40 real KITTI raw frames through KittiRawSequence::scan (bin parse, finiteness
// check, per-point azimuth times). Reports bytes/s of .bin input.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/kitti_raw.hpp"

namespace {

const std::filesystem::path kDrive =
    std::filesystem::path(UNILIPS_DATA_DIR) / "kitti_raw/2011_09_26/2011_09_26_drive_0013_sync";

void BM_KittiRawScans(benchmark::State& state) {
  const unilips::io::KittiRawSequence seq(kDrive);
  std::size_t bytes = 0, points = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < seq.numFrames(); ++i) {
      const unilips::core::PointCloud cloud = seq.scan(i);
      benchmark::DoNotOptimize(cloud.xyz.data());
      bytes += std::filesystem::file_size(seq.scanPath(i));
      points += cloud.size();
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.SetItemsProcessed(static_cast<int64_t>(points));
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations() * seq.numFrames()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_KittiRawScans)->Unit(benchmark::kMillisecond);

void BM_KittiBinOnly(benchmark::State& state) {
  const unilips::io::KittiRawSequence seq(kDrive);
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < seq.numFrames(); ++i) {
      const unilips::core::PointCloud cloud = unilips::io::readKittiBin(seq.scanPath(i));
      benchmark::DoNotOptimize(cloud.xyz.data());
      bytes += cloud.size() * 16;
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_KittiBinOnly)->Unit(benchmark::kMillisecond);

void BM_OpenKittiRaw(benchmark::State& state) {
  for (auto _ : state) {
    const unilips::io::KittiRawSequence seq(kDrive);
    benchmark::DoNotOptimize(seq.numFrames());
  }
}
BENCHMARK(BM_OpenKittiRaw)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
