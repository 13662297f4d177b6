// core::KdTree on a 2 M-point cloud shaped like LiDAR data: a ground plane scanned from five
// sensor positions (density ~ 1/range), building facades and a tilted plane over a
// 200 m x 200 m area, with 2 cm noise (seeded, built once).
// Benchmarks: tree build; radius (0.2 m) queries; 1-NN queries. Queries are perturbed copies
// of cloud points, as in scan matching and label transfer. Single-threaded.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "unilips/core/kdtree.hpp"

namespace {

using unilips::core::KdTree;

constexpr std::size_t kPoints = 2'000'000;
constexpr std::size_t kQueries = 100'000;
constexpr float kHalf = 100.f;  // the area is [-100, 100] m in x and y

std::vector<Eigen::Vector3f> makeCloud() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<float> u(-kHalf, kHalf), u01(0.f, 1.f);
  std::normal_distribution<float> noise(0.f, 0.02f);
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(kPoints);
  for (std::size_t i = 0; i < kPoints; ++i) {
    const float r = u01(rng);
    Eigen::Vector3f p;
    if (r < 0.55f) {  // ground, slightly sloped, swept from 5 sensor positions along a road
      // (range uniform in 3..100 m, so density falls as 1/range as in a spinning LiDAR scan)
      const float ox = -80.f + 40.f * static_cast<float>(static_cast<int>(5 * u01(rng)) % 5);
      const float range = 3.f + 97.f * u01(rng), az = 6.2831853f * u01(rng);
      float x = ox + range * std::cos(az), y = range * std::sin(az);
      x = std::clamp(x, -kHalf, kHalf);
      y = std::clamp(y, -kHalf, kHalf);
      p = {x, y, 0.01f * x - 0.005f * y};
    } else if (r < 0.75f) {  // facades along x at y = -40, 0, 40 (street walls), 0..15 m tall
      const float x = u(rng), z = 15.f * u01(rng);
      const int k = static_cast<int>(3 * u01(rng));
      p = {x, -40.f + 40.f * k + 8.f, z};
    } else if (r < 0.92f) {  // facades along y at x = -60, 20, 70
      const float y = u(rng), z = 12.f * u01(rng);
      const int k = static_cast<int>(3 * u01(rng));
      const float xs[3] = {-60.f, 20.f, 70.f};
      p = {xs[k < 3 ? k : 2], y, z};
    } else {  // a tilted roof / embankment plane
      const float x = 40.f * u01(rng) - 20.f, y = u(rng);
      p = {x, y, 3.f + 0.3f * x};
    }
    p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    pts.push_back(p);
  }
  return pts;
}

const std::vector<Eigen::Vector3f>& cloud() {
  static const std::vector<Eigen::Vector3f> c = makeCloud();
  return c;
}

const KdTree& tree() {
  static const KdTree t(cloud());
  return t;
}

const std::vector<Eigen::Vector3f>& queries() {
  static const std::vector<Eigen::Vector3f> q = [] {
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<std::size_t> pick(0, kPoints - 1);
    std::normal_distribution<float> jitter(0.f, 0.05f);
    std::vector<Eigen::Vector3f> out;
    out.reserve(kQueries);
    for (std::size_t i = 0; i < kQueries; ++i)
      out.push_back(cloud()[pick(rng)] + Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng)));
    return out;
  }();
  return q;
}

void BM_KdTreeBuild2M(benchmark::State& state) {
  const auto& pts = cloud();
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<Eigen::Vector3f> copy = pts;  // the tree takes its points by value
    state.ResumeTiming();
    const KdTree t(std::move(copy));
    benchmark::DoNotOptimize(t.size());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * pts.size()));
}
BENCHMARK(BM_KdTreeBuild2M)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_KdTreeRadius02(benchmark::State& state) {
  const KdTree& t = tree();
  const auto& q = queries();
  std::size_t i = 0, neighbours = 0, n = 0;
  for (auto _ : state) {
    const auto nb = t.radius(q[i], 0.2f);
    benchmark::DoNotOptimize(nb.data());
    neighbours += nb.size();
    ++n;
    if (++i == q.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<int64_t>(n));
  state.counters["neighbours/query"] = n ? double(neighbours) / double(n) : 0.0;
}
BENCHMARK(BM_KdTreeRadius02)->Unit(benchmark::kMicrosecond);

void BM_KdTreeNearest(benchmark::State& state) {
  const KdTree& t = tree();
  const auto& q = queries();
  std::size_t i = 0;
  double dsum = 0;
  for (auto _ : state) {
    const auto nb = t.nearest(q[i]);
    benchmark::DoNotOptimize(nb);
    dsum += nb.distance_sq;
    if (++i == q.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["mean_d2_m2"] = state.iterations() ? dsum / double(state.iterations()) : 0.0;
}
BENCHMARK(BM_KdTreeNearest)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
