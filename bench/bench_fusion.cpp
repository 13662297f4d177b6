// The fusion stage of §3.3 on synthetic maps at the map's 0.1 m voxel spacing (seeded, built
// once): a ground plane (road / sidewalk / terrain stripes, car patches) plus building facades,
// 2 cm jitter, 30 % of the points unlabelled and 5 % label noise, in random order (as the map's
// voxel hash map yields them).
// Benchmarks: Algorithm 1 label propagation on 5 M points with 1 and 2 threads (index build
// included; items = points); MapIndex build on 5 M points; label accumulation of one 110 k-point
// scan into a 1 M-point map; one f_IWU step with the paper's rule and with free-space evidence.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "unilips/fusion/accumulation.hpp"
#include "unilips/fusion/iwu.hpp"
#include "unilips/fusion/map_index.hpp"
#include "unilips/fusion/propagation.hpp"

namespace {

using namespace unilips::fusion;

struct Map {
  std::vector<Eigen::Vector3f> pts;
  std::vector<uint16_t> labels;
};

// side x side ground points at 0.1 m, plus `walls` facades 5 m high along x, side/10 m long.
Map makeMap(int side, int walls) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> jitter(-0.02f, 0.02f), u01(0.f, 1.f);
  const std::vector<uint16_t> noise = {10, 40, 48, 50, 70, 72, 80};
  Map m;
  m.pts.reserve(static_cast<std::size_t>(side) * side +
                static_cast<std::size_t>(walls) * side * 50);
  auto push = [&](float x, float y, float z, uint16_t l) {
    m.pts.emplace_back(x + jitter(rng), y + jitter(rng), z + jitter(rng));
    const float r = u01(rng);
    m.labels.push_back(r < 0.30f ? 0 : (r < 0.35f ? noise[rng() % noise.size()] : l));
  };
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const float x = 0.1f * i, y = 0.1f * j, s = std::fmod(y, 20.f);
      uint16_t l = s < 7.f ? 40 : (s < 10.f ? 48 : 72);  // road, sidewalk, terrain
      if (l == 40 && std::fmod(x, 12.f) < 4.5f && s > 1.f && s < 3.f) l = 10;  // parked cars
      push(x, y, 0.f, l);
    }
  for (int w = 0; w < walls; ++w)
    for (int i = 0; i < side; ++i)
      for (int k = 0; k < 50; ++k) push(0.1f * i, 20.f * w + 9.5f, 0.1f * k + 0.1f, 50);
  // The static map comes out of a voxel hash map: spatially random order.
  std::vector<std::size_t> perm(m.pts.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  Map shuffled;
  for (const std::size_t i : perm) {
    shuffled.pts.push_back(m.pts[i]);
    shuffled.labels.push_back(m.labels[i]);
  }
  return shuffled;
}

const Map& bigMap() {
  static const Map m = makeMap(2000, 10);  // 4 M ground + 1 M facade points
  return m;
}
const Map& cityBlock() {
  static const Map m = makeMap(900, 4);  // 0.81 M ground + 0.18 M facade points (~1 M)
  return m;
}

// A 110 k-point scan of the 1 M map from a sensor at (45, 45, 1.7): map points within 40 m,
// subsampled, 3 cm noise, in the sensor frame; labels as the map's.
struct Scan {
  std::vector<Eigen::Vector3f> pts;
  std::vector<uint16_t> labels;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};
const Scan& scan() {
  static const Scan s = [] {
    Scan s;
    s.T.translation() = Eigen::Vector3d(45, 45, 1.7);
    const Eigen::Vector3f o = s.T.translation().cast<float>();
    const Map& m = cityBlock();
    std::mt19937 rng(9);
    std::normal_distribution<float> n(0.f, 0.03f);
    std::vector<std::size_t> near;
    for (std::size_t i = 0; i < m.pts.size(); ++i)
      if ((m.pts[i] - o).squaredNorm() < 40.f * 40.f) near.push_back(i);
    for (std::size_t k = 0; k < 110'000; ++k) {
      const std::size_t i = near[rng() % near.size()];
      s.pts.push_back(m.pts[i] - o + Eigen::Vector3f(n(rng), n(rng), n(rng)));
      s.labels.push_back(m.labels[i]);
    }
    return s;
  }();
  return s;
}

void BM_Propagate5M(benchmark::State& state) {
  const Map& m = bigMap();
  PropagationConfig c;
  c.num_threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(propagate(m.pts, m.labels, c));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(m.pts.size()));
}
BENCHMARK(BM_Propagate5M)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MapIndexBuild5M(benchmark::State& state) {
  const Map& m = bigMap();
  for (auto _ : state) {
    const MapIndex index(m.pts, 0.2f);
    benchmark::DoNotOptimize(index.numCells());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(m.pts.size()));
}
BENCHMARK(BM_MapIndexBuild5M)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AccumulateScan(benchmark::State& state) {
  const Map& m = cityBlock();
  const Scan& s = scan();
  const MapIndex index(m.pts);
  AccumulationConfig c;
  c.num_threads = static_cast<int>(state.range(0));
  LabelAccumulator acc(index, m.pts.size(), c);
  for (auto _ : state) acc.addScan(s.pts, s.T, s.labels);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.pts.size()));
  state.counters["associated_per_scan"] =
      static_cast<double>(acc.associated()) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_AccumulateScan)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_IwuScan(benchmark::State& state) {
  const Map& m = cityBlock();
  const Scan& s = scan();
  const MapIndex index(m.pts);
  std::vector<LabelCounts> counts(m.pts.size());
  for (std::size_t i = 0; i < m.pts.size(); ++i) counts[i].add(m.labels[i]);
  IwuConfig c;
  c.free_space_evidence = state.range(0) != 0;
  StaticProbability iwu(m.pts, index, counts, c);
  for (auto _ : state) iwu.addScan(s.pts, s.T);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.pts.size()));
  state.counters["in_updates"] = static_cast<double>(iwu.lastScan().in);
  state.counters["seen_through"] = static_cast<double>(iwu.lastScan().seen_through);
}
BENCHMARK(BM_IwuScan)
    ->ArgName("free_space")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
