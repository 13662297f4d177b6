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
  packed_.resize(points.size());
  // The gather is independent per slot (and touches fresh memory: in parallel); the cell
  // boundaries follow in one sequential pass over the keys.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keyed.size(), 16384), [&](const auto& r) {
    for (std::size_t s = r.begin(); s != r.end(); ++s) {
      original_[s] = keyed[s].second;
      sorted_[s] = points[static_cast<std::size_t>(keyed[s].second)];
      packed_[s] = {sorted_[s].x(), sorted_[s].y(), sorted_[s].z(), keyed[s].second};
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
  table_.assign(table_size, Slot{kEmpty, 0, 0});
  for (std::size_t c = 0; c < cell_key_.size(); ++c) {
    uint64_t h = mix(cell_key_[c]) & table_mask_;
    while (table_[h].key != kEmpty) h = (h + 1) & table_mask_;
    table_[h] = Slot{cell_key_[c], cell_begin_[c], cell_begin_[c + 1]};
  }
}

MapIndex::Range MapIndex::findCell(int64_t x, int64_t y, int64_t z) const {
  if (x < lo_[0] || x > hi_[0] || y < lo_[1] || y > hi_[1] || z < lo_[2] || z > hi_[2]) return {};
  const uint64_t key = pack(x, y, z);
  for (uint64_t h = mix(key) & table_mask_;; h = (h + 1) & table_mask_) {
    const Slot& slot = table_[h];  // key and slot range in one cache line
    if (slot.key == key) return {slot.begin, slot.end};
    if (slot.key == kEmpty) return {};
  }
}

void MapIndex::scanCell(Range cell, const Eigen::Vector3f& p, int& best, float& best_d2) const {
  for (uint32_t s = cell.begin; s < cell.end; ++s) {
    const float d2 = packed_[s].distanceSq(p);
    const int i = packed_[s].index;
    if (d2 < best_d2 || (d2 == best_d2 && (best < 0 || i < best))) {
      best = i;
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
  int64_t k_first = k_min;
  if (k_min == 0) {
    // p's own cell, then the 26 around it nearest first, each while it may hold a better or
    // tied point (most searches end here: the next shell is a whole cell away).
    scanCell(findCell(c[0], c[1], c[2]), p, best, best_d2);
    float gap2[3][3];  // per axis, offset -1 / 0 / +1: squared gap to that cell row, m^2
    for (int a = 0; a < 3; ++a)
      for (int d = -1; d <= 1; ++d) {
        const int64_t q[3] = {a == 0 ? c[0] + d : c[0], a == 1 ? c[1] + d : c[1],
                              a == 2 ? c[2] + d : c[2]};
        gap2[a][d + 1] = boxDist2(q);  // the other two axes add 0: p lies in their row
      }
    struct Near {
      float d2;
      int dx, dy, dz;
    };
    Near around[26];
    int count = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if ((dx == 0 && dy == 0 && dz == 0) || c[0] + dx < lo_[0] || c[0] + dx > hi_[0] ||
              c[1] + dy < lo_[1] || c[1] + dy > hi_[1] || c[2] + dz < lo_[2] || c[2] + dz > hi_[2])
            continue;
          const Near n{gap2[0][dx + 1] + gap2[1][dy + 1] + gap2[2][dz + 1], dx, dy, dz};
          if (n.d2 > best_d2) continue;
          int k = count++;  // insertion sort by gap
          for (; k > 0 && around[k - 1].d2 > n.d2; --k) around[k] = around[k - 1];
          around[k] = n;
        }
    for (int k = 0; k < count && around[k].d2 <= best_d2; ++k)
      scanCell(findCell(c[0] + around[k].dx, c[1] + around[k].dy, c[2] + around[k].dz), p, best,
               best_d2);
    k_first = 2;
  }
  // Chebyshev shells of cells around p's cell; shell k holds only points farther than
  // (k - 1) * cell_m, so the search stops once that exceeds the best distance.
  for (int64_t k = k_first; k <= k_max; ++k) {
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
          scanCell(findCell(q[0], q[1], q[2]), p, best, best_d2);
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
        const Range cell = findCell(x, y, z);
        for (uint32_t s = cell.begin; s < cell.end; ++s)
          if (packed_[s].distanceSq(p) <= r2) out.push_back(packed_[s].index);
      }
  std::sort(out.begin(), out.end());
}

MapIndex::NearestTwo MapIndex::nearestTwo(const Eigen::Vector3f& p, float r_m,
                                          const std::vector<uint8_t>& flags) const {
  NearestTwo out;
  if (original_.empty() || !(r_m >= 0.f) || !std::isfinite(r_m) || !p.allFinite()) return out;
  if (flags.size() != packed_.size())
    throw std::invalid_argument("MapIndex::nearestTwo: one flag per point expected");
  const float eps = 1e-4f * cell_m_, r2 = r_m * r_m;
  int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo_[a], cellCoord(p[a] - r_m - eps, inv_cell_));
    hi[a] = std::min(hi_[a], cellCoord(p[a] + r_m + eps, inv_cell_));
    if (lo[a] > hi[a]) return out;
  }
  // Per axis and cell offset the gap from p to the cell, slightly underestimated, m^2.
  auto gap2 = [&](int a, int64_t q) {
    const float l = static_cast<float>(q) * cell_m_;
    const float d = std::max(0.f, std::max(l - p[a], p[a] - (l + cell_m_)) - eps);
    return d * d;
  };
  // The cells within r_m, nearest first (at most 3 per axis when r_m <= cell_m; larger radii
  // take them in grid order), each visited while it may still hold a better or tied point.
  struct Near {
    float d2;
    int64_t x, y, z;
  };
  Near cells[27];
  int count = 0;
  const bool sorted = (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1) <= 27;
  float all_d2 = r2, sub_d2 = r2;  // as nearest(): a point at exactly r_m is accepted
  auto visit = [&](const Near& c) {
    if (c.d2 > sub_d2) return;  // sub_d2 >= all_d2: nothing there can improve either
    const Range cell = findCell(c.x, c.y, c.z);
    for (uint32_t s = cell.begin; s < cell.end; ++s) {
      const float d2 = packed_[s].distanceSq(p);
      if (d2 > r2) continue;
      const int i = packed_[s].index;
      if (d2 < all_d2 || (d2 == all_d2 && (out.all < 0 || i < out.all))) {
        out.all = i;
        all_d2 = d2;
      }
      if (flags[static_cast<std::size_t>(i)] &&
          (d2 < sub_d2 || (d2 == sub_d2 && (out.sub < 0 || i < out.sub)))) {
        out.sub = i;
        sub_d2 = d2;
      }
    }
  };
  for (int64_t x = lo[0]; x <= hi[0]; ++x)
    for (int64_t y = lo[1]; y <= hi[1]; ++y)
      for (int64_t z = lo[2]; z <= hi[2]; ++z) {
        const Near c{gap2(0, x) + gap2(1, y) + gap2(2, z), x, y, z};
        if (!sorted) {
          visit(c);
        } else if (c.d2 <= r2) {
          int k = count++;  // insertion sort by gap
          for (; k > 0 && cells[k - 1].d2 > c.d2; --k) cells[k] = cells[k - 1];
          cells[k] = c;
        }
      }
  for (int k = 0; k < count && cells[k].d2 <= sub_d2; ++k) visit(cells[k]);
  if (out.all >= 0) out.all_d2 = all_d2;
  if (out.sub >= 0) out.sub_d2 = sub_d2;
  return out;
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
        const Range c = findCell(x + dx, y + dy, z + dz);
        if (c.begin < c.end) out.emplace_back(c.begin, c.end);
      }
}

ScanMatches matchScan(const MapIndex& map, const std::vector<Eigen::Vector3f>& scan_sensor,
                      const Eigen::Isometry3f& T_world_scan, float radius_m) {
  ScanMatches out;
  out.radius_m = radius_m;
  out.match.resize(scan_sensor.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, scan_sensor.size(), 2048),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t j = r.begin(); j != r.end(); ++j) {
                        ScanMatches::Match& m = out.match[j];
                        m.index =
                            map.nearest(T_world_scan * scan_sensor[j], radius_m, &m.distance_sq);
                        if (m.index < 0) m.distance_sq = 0.f;
                      }
                    });
  return out;
}

}  // namespace unilips::fusion
