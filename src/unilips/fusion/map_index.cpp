#include "unilips/fusion/map_index.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace unilips::fusion {
namespace {

constexpr int kBits = 21;                               // per axis in the packed key
constexpr int64_t kOffset = int64_t{1} << (kBits - 1);  // 2^20
constexpr int64_t kLimit = kOffset - 2;                 // |cell| <= kLimit (room for neighbours)
constexpr uint64_t kAxisMask = (uint64_t{1} << kBits) - 1;
constexpr uint64_t kEmpty = ~uint64_t{0};

uint64_t pack(int64_t x, int64_t y, int64_t z) {
  return (static_cast<uint64_t>(x + kOffset) << (2 * kBits)) |
         (static_cast<uint64_t>(y + kOffset) << kBits) | static_cast<uint64_t>(z + kOffset);
}

int64_t unpack(uint64_t key, int axis) {
  return static_cast<int64_t>((key >> ((2 - axis) * kBits)) & kAxisMask) - kOffset;
}

// splitmix64 finaliser: packed keys of neighbouring cells differ in few bits.
uint64_t mix(uint64_t k) {
  k ^= k >> 31;
  k *= 0x7fb5d329728ea185ULL;
  k ^= k >> 27;
  k *= 0x81dadef4bc2dd44dULL;
  return k ^ (k >> 33);
}

// Cell coordinate of v, clamped far outside the valid range for absurd values.
int64_t cellCoord(float v, float inv_cell) {
  double f = std::floor(static_cast<double>(v) * inv_cell);
  if (!(f >= -1e12)) f = -1e12;  // also NaN
  if (!(f <= 1e12)) f = 1e12;
  return static_cast<int64_t>(f);
}

}  // namespace

MapIndex::MapIndex(const std::vector<Eigen::Vector3f>& points, float cell_m)
    : cell_m_(cell_m), inv_cell_(1.f / cell_m) {
  if (!(cell_m > 0.f) || !std::isfinite(cell_m))
    throw std::invalid_argument("MapIndex: cell_m must be > 0");
  std::vector<std::pair<uint64_t, int>> keyed(points.size());
  std::atomic<std::size_t> bad{points.size()};  // smallest invalid point index
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16384), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      int64_t c[3] = {0, 0, 0};
      for (int a = 0; a < 3; ++a) c[a] = cellCoord(points[i][a], inv_cell_);
      const bool ok = points[i].allFinite() && std::max({c[0], c[1], c[2]}) <= kLimit &&
                      std::min({c[0], c[1], c[2]}) >= -kLimit;
      if (!ok) {
        std::size_t cur = bad.load();
        while (i < cur && !bad.compare_exchange_weak(cur, i)) {
        }
        continue;
      }
      keyed[i] = {pack(c[0], c[1], c[2]), static_cast<int>(i)};
    }
  });
  if (bad.load() < points.size())
    throw std::invalid_argument("MapIndex: point " + std::to_string(bad.load()) +
                                " is not finite or lies outside the grid range");
  tbb::parallel_sort(keyed.begin(), keyed.end());
  sorted_.resize(points.size());
  original_.resize(points.size());
  // The gather is independent per slot (and touches fresh memory: in parallel); the cell
  // boundaries follow in one sequential pass over the keys.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keyed.size(), 16384), [&](const auto& r) {
    for (std::size_t s = r.begin(); s != r.end(); ++s) {
      original_[s] = keyed[s].second;
      sorted_[s] = points[static_cast<std::size_t>(keyed[s].second)];
    }
  });
  for (std::size_t s = 0; s < keyed.size(); ++s)
    if (s == 0 || keyed[s].first != keyed[s - 1].first) {
      cell_key_.push_back(keyed[s].first);
      cell_begin_.push_back(static_cast<uint32_t>(s));
    }
  cell_begin_.push_back(static_cast<uint32_t>(points.size()));
  for (const uint64_t key : cell_key_)
    for (int a = 0; a < 3; ++a) {
      lo_[a] = std::min(lo_[a], unpack(key, a));
      hi_[a] = std::max(hi_[a], unpack(key, a));
    }
  std::size_t table_size = 16;
  while (table_size < 2 * cell_key_.size()) table_size *= 2;
  table_mask_ = table_size - 1;
  table_key_.assign(table_size, kEmpty);
  table_cell_.assign(table_size, -1);
  for (std::size_t c = 0; c < cell_key_.size(); ++c) {
    uint64_t h = mix(cell_key_[c]) & table_mask_;
    while (table_key_[h] != kEmpty) h = (h + 1) & table_mask_;
    table_key_[h] = cell_key_[c];
    table_cell_[h] = static_cast<int>(c);
  }
}

int MapIndex::findCell(int64_t x, int64_t y, int64_t z) const {
  if (x < lo_[0] || x > hi_[0] || y < lo_[1] || y > hi_[1] || z < lo_[2] || z > hi_[2]) return -1;
  const uint64_t key = pack(x, y, z);
  for (uint64_t h = mix(key) & table_mask_;; h = (h + 1) & table_mask_) {
    if (table_key_[h] == key) return table_cell_[h];
    if (table_key_[h] == kEmpty) return -1;
  }
}

void MapIndex::scanCell(int cell, const Eigen::Vector3f& p, int& best, float& best_d2) const {
  for (uint32_t s = cell_begin_[cell]; s < cell_begin_[cell + 1]; ++s) {
    const float d2 = (sorted_[s] - p).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && (best < 0 || original_[s] < best))) {
      best = original_[s];
      best_d2 = d2;
    }
  }
}

int MapIndex::nearest(const Eigen::Vector3f& p, float max_dist_m, float* distance_sq_out) const {
  if (original_.empty() || !(max_dist_m >= 0.f) || !p.allFinite()) return -1;
  float best_d2 = max_dist_m * max_dist_m;  // +inf for an unbounded search
  int best = -1;
  const float eps = 1e-4f * cell_m_;  // keeps the cell pruning conservative under rounding
  int64_t c[3];
  int64_t k_min = 0, k_max = 0;  // shells below k_min miss the occupied bounds
  for (int a = 0; a < 3; ++a) {
    c[a] = cellCoord(p[a], inv_cell_);
    k_min = std::max({k_min, lo_[a] - c[a], c[a] - hi_[a]});
    k_max = std::max({k_max, hi_[a] - c[a], c[a] - lo_[a]});
  }
  // Squared distance from p to cell (x, y, z), slightly underestimated.
  auto boxDist2 = [&](const int64_t(&q)[3]) {
    float d2 = 0.f;
    for (int a = 0; a < 3; ++a) {
      const float lo = static_cast<float>(q[a]) * cell_m_;
      const float d = std::max(0.f, std::max(lo - p[a], p[a] - (lo + cell_m_)) - eps);
      d2 += d * d;
    }
    return d2;
  };
  // Chebyshev shells of cells around p's cell; shell k holds only points farther than
  // (k - 1) * cell_m, so the search stops once that exceeds the best distance.
  for (int64_t k = k_min; k <= k_max; ++k) {
    if (k >= 2) {
      const float gap = static_cast<float>(k - 1) * cell_m_ - eps;
      if (gap > 0.f && gap * gap > best_d2) break;
    }
    const int64_t x0 = std::max(-k, lo_[0] - c[0]), x1 = std::min(k, hi_[0] - c[0]);
    const int64_t y0 = std::max(-k, lo_[1] - c[1]), y1 = std::min(k, hi_[1] - c[1]);
    const int64_t z0 = std::max(-k, lo_[2] - c[2]), z1 = std::min(k, hi_[2] - c[2]);
    for (int64_t dx = x0; dx <= x1; ++dx)
      for (int64_t dy = y0; dy <= y1; ++dy) {
        const bool rim = dx == -k || dx == k || dy == -k || dy == k;
        const int64_t step = rim || k == 0 ? 1 : 2 * k;
        for (int64_t dz = rim ? z0 : -k; dz <= z1; dz += step) {
          if (dz < z0) continue;
          const int64_t q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
          if (boxDist2(q) > best_d2) continue;
          const int cell = findCell(q[0], q[1], q[2]);
          if (cell >= 0) scanCell(cell, p, best, best_d2);
        }
      }
  }
  if (best >= 0 && distance_sq_out) *distance_sq_out = best_d2;
  return best;
}

void MapIndex::radius(const Eigen::Vector3f& p, float r_m, std::vector<int>& out) const {
  out.clear();
  if (original_.empty() || !(r_m >= 0.f) || !std::isfinite(r_m) || !p.allFinite()) return;
  const float eps = 1e-4f * cell_m_, r2 = r_m * r_m;
  int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo_[a], cellCoord(p[a] - r_m - eps, inv_cell_));
    hi[a] = std::min(hi_[a], cellCoord(p[a] + r_m + eps, inv_cell_));
  }
  for (int64_t x = lo[0]; x <= hi[0]; ++x)
    for (int64_t y = lo[1]; y <= hi[1]; ++y)
      for (int64_t z = lo[2]; z <= hi[2]; ++z) {
        const int cell = findCell(x, y, z);
        if (cell < 0) continue;
        for (uint32_t s = cell_begin_[cell]; s < cell_begin_[cell + 1]; ++s)
          if ((sorted_[s] - p).squaredNorm() <= r2) out.push_back(original_[s]);
      }
  std::sort(out.begin(), out.end());
}

int64_t MapIndex::keyOffset(int dx, int dy, int dz) {
  return (static_cast<int64_t>(dx) << (2 * kBits)) + (static_cast<int64_t>(dy) << kBits) + dz;
}

void MapIndex::neighbourCells(std::size_t cell,
                              std::vector<std::pair<uint32_t, uint32_t>>& out) const {
  out.clear();
  const uint64_t key = cell_key_[cell];
  const int64_t x = unpack(key, 0), y = unpack(key, 1), z = unpack(key, 2);
  for (int64_t dx = -1; dx <= 1; ++dx)
    for (int64_t dy = -1; dy <= 1; ++dy)
      for (int64_t dz = -1; dz <= 1; ++dz) {
        const int c = findCell(x + dx, y + dy, z + dz);
        if (c >= 0) out.emplace_back(cell_begin_[c], cell_begin_[c + 1]);
      }
}

}  // namespace unilips::fusion
