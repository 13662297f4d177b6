#include "unilips/outputs/densify/occlusion_culling.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "unilips/outputs/densify/spherical_bins.hpp"

namespace unilips::densify {
namespace {

using detail::BinGrid;

constexpr uint32_t kNoBin = std::numeric_limits<uint32_t>::max();
constexpr std::size_t kGrain = 16384;  // points per parallel task

void validate(const CullingConfig& c) {
  auto bad_bin = [](double deg) { return !(deg > 0.0 && deg <= 360.0); };
  if (bad_bin(c.azimuth_bin_deg) || bad_bin(c.elevation_bin_deg))
    throw std::invalid_argument("visibleMask: bin sizes must lie in (0, 360] deg");
  if (!(c.alpha >= 0.0) || !(c.base_m >= 0.0) || !(c.fixed_threshold_m >= 0.0) ||
      !(c.zbuffer_epsilon_m >= 0.0))
    throw std::invalid_argument("visibleMask: thresholds must be >= 0");
}

// Positive floats order like their bit patterns, so an atomic integer min is a float min.
uint32_t bitsOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
float floatOf(uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

void atomicMin(std::atomic<uint32_t>& slot, uint32_t value) {
  uint32_t current = slot.load(std::memory_order_relaxed);
  while (value < current &&
         !slot.compare_exchange_weak(current, value, std::memory_order_relaxed)) {
  }
}

void atomicMax(std::atomic<uint32_t>& slot, uint32_t value) {
  uint32_t current = slot.load(std::memory_order_relaxed);
  while (value > current &&
         !slot.compare_exchange_weak(current, value, std::memory_order_relaxed)) {
  }
}

struct Scratch {
  std::vector<uint32_t> bin;  // bin of each point, kNoBin when it takes no part
  std::vector<float> range;   // range of each point, m
  bool busy = false;
};

// Marks a scratch busy, sized for n points, for the lifetime of one call.
class ScratchLease {
 public:
  ScratchLease(Scratch& s, std::size_t n) : s_(s) {
    s_.busy = true;
    if (s_.bin.size() < n) {
      s_.bin.resize(n);
      s_.range.resize(n);
    }
  }
  ~ScratchLease() { s_.busy = false; }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;

 private:
  Scratch& s_;
};

}  // namespace

double cullingTolerance(const CullingConfig& c, double range_m) {
  switch (c.rule) {
    case CullingRule::none:
      return std::numeric_limits<double>::infinity();
    case CullingRule::fixed:
      return c.fixed_threshold_m;
    case CullingRule::adaptive:
      return c.base_m + c.alpha * range_m;
    case CullingRule::zbuffer:
      return c.zbuffer_epsilon_m;
  }
  return 0.0;
}

std::vector<uint8_t> visibleMask(const std::vector<Eigen::Vector3f>& points,
                                 const CullingConfig& config) {
  const std::size_t n = points.size();
  if (config.rule == CullingRule::none) return std::vector<uint8_t>(n, 1);
  validate(config);
  const BinGrid grid(config);
  const auto min_range = static_cast<float>(config.min_range_m);

  // Pass 1: bin and range of every point, and the span of bins in use (whole rows), so that the
  // r_min grid covers only the elevations present and stays small enough for the cache.
  // Per-point scratch kept by the calling thread across calls: a fresh 12 MB per frame costs
  // more in page faults and zeroing than the culling. A thread waiting inside the loops below
  // may run another caller's task (nested TBB), so a busy scratch is never shared.
  thread_local Scratch kept_scratch;
  Scratch fresh_scratch;
  Scratch& scratch = kept_scratch.busy ? fresh_scratch : kept_scratch;
  const ScratchLease lease(scratch, n);
  // The tasks see the scratch through these pointers (a thread_local named inside a task would
  // be that worker's own).
  uint32_t* const bin = scratch.bin.data();
  float* const range = scratch.range.data();
  std::atomic<uint32_t> lowest{kNoBin}, highest{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const auto& block) {
    uint32_t lo = kNoBin, hi = 0;
    grid.binsOf(points.data() + block.begin(), block.size(), bin + block.begin());
    for (std::size_t i = block.begin(); i != block.end(); ++i) {
      const float r = points[i].norm();
      range[i] = r;
      if (!(std::isfinite(r) && r >= min_range)) {
        bin[i] = kNoBin;
        continue;
      }
      lo = std::min(lo, bin[i]);
      hi = std::max(hi, bin[i]);
    }
    atomicMin(lowest, lo);
    atomicMax(highest, hi);
  });
  std::vector<uint8_t> mask(n, 0);
  if (lowest.load() == kNoBin) return mask;
  const auto cols = static_cast<uint32_t>(grid.cols);
  const uint32_t first = lowest.load() / cols * cols;
  const std::size_t used = (highest.load() / cols + 1) * cols - first;

  // Pass 2: r_min per bin.
  std::vector<std::atomic<uint32_t>> r_min(used);
  const uint32_t kEmpty = bitsOf(std::numeric_limits<float>::infinity());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, used, 1 << 16), [&](const auto& block) {
    for (std::size_t b = block.begin(); b != block.end(); ++b)
      r_min[b].store(kEmpty, std::memory_order_relaxed);
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const auto& block) {
    for (std::size_t i = block.begin(); i != block.end(); ++i)
      if (bin[i] != kNoBin) atomicMin(r_min[bin[i] - first], bitsOf(range[i]));
  });

  // Pass 3: the rule, r <= r_min + T(r) for the adaptive one (§3.4).
  const auto alpha = static_cast<float>(config.rule == CullingRule::adaptive ? config.alpha : 0.0);
  const auto base = static_cast<float>(cullingTolerance(config, 0.0));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const auto& block) {
    for (std::size_t i = block.begin(); i != block.end(); ++i) {
      if (bin[i] == kNoBin) continue;
      const float nearest = floatOf(r_min[bin[i] - first].load(std::memory_order_relaxed));
      mask[i] = range[i] <= nearest + base + alpha * range[i] ? 1 : 0;
    }
  });
  return mask;
}

}  // namespace unilips::densify
