#include "unilips/core/map_index.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "unilips/core/hash.hpp"
#include "unilips/core/map_index_grid.hpp"

namespace unilips::core {

using core::mixBits;
using grid::blockKey;
using grid::cellCoord;
using grid::kBlockCells;
using grid::kEmpty;
using grid::kLimit;
using grid::localCell;
using grid::pack;
using grid::unpack;

MapIndex::MapIndex(const std::vector<Eigen::Vector3f>& points, float cell_m, Use use)
    : cell_m_(cell_m), inv_cell_(1.f / cell_m) {
  if (!(cell_m > 0.f) || !std::isfinite(cell_m))
    throw std::invalid_argument("MapIndex: cell_m must be > 0");
  // The records are sorted in place (16 bytes per point; a separate sorted copy of (key,
  // index) pairs took as much again: 130 MB more at the peak for an 8 M-point map). Each record
  // first carries its cell key in its first 8 bytes (copied in and out with memcpy, never read
  // as floats), then, sorted by (key, index), its point.
  static_assert(sizeof(Packed) == 16 && std::is_trivially_copyable_v<Packed>);
  const auto keyOf = [](const Packed& r) {
    uint64_t key;
    std::memcpy(&key, &r, sizeof key);
    return key;
  };
  packed_.resize(points.size());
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
      const uint64_t key = pack(c[0], c[1], c[2]);
      std::memcpy(&packed_[i], &key, sizeof key);
      packed_[i].z = 0.f;
      packed_[i].index = static_cast<int32_t>(i);
    }
  });
  if (bad.load() < points.size())
    throw std::invalid_argument("MapIndex: point " + std::to_string(bad.load()) +
                                " is not finite or lies outside the grid range");
  tbb::parallel_sort(packed_.begin(), packed_.end(), [&](const Packed& a, const Packed& b) {
    const uint64_t ka = keyOf(a), kb = keyOf(b);
    return ka < kb || (ka == kb && a.index < b.index);
  });
  // The cell boundaries in one sequential pass over the keys, then every record's point (the
  // gather is independent per slot: in parallel).
  for (std::size_t s = 0; s < packed_.size(); ++s)
    if (s == 0 || keyOf(packed_[s]) != keyOf(packed_[s - 1])) {
      cell_key_.push_back(keyOf(packed_[s]));
      cell_begin_.push_back(static_cast<uint32_t>(s));
    }
  cell_begin_.push_back(static_cast<uint32_t>(points.size()));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, packed_.size(), 16384), [&](const auto& r) {
    for (std::size_t s = r.begin(); s != r.end(); ++s) {
      const Eigen::Vector3f& p = points[static_cast<std::size_t>(packed_[s].index)];
      packed_[s].x = p.x(), packed_[s].y = p.y(), packed_[s].z = p.z();
    }
  });
  for (const uint64_t key : cell_key_)
    for (int a = 0; a < 3; ++a) {
      lo_[a] = std::min(lo_[a], unpack(key, a));
      hi_[a] = std::max(hi_[a], unpack(key, a));
    }
  if (use == Use::grid_walk) return;  // no look-up table: table_ stays empty
  // Blocks of 4 x 4 x 4 cells when they hold 8 cells or more on average (a block's 64 ranges
  // then cost at most 64 bytes per cell); a plain per-cell table otherwise.
  std::vector<uint64_t> block_keys;
  for (const uint64_t key : cell_key_) {
    const uint64_t b = blockKey(unpack(key, 0), unpack(key, 1), unpack(key, 2));
    if (block_keys.empty() || block_keys.back() != b) block_keys.push_back(b);
  }
  std::sort(block_keys.begin(), block_keys.end());
  block_keys.erase(std::unique(block_keys.begin(), block_keys.end()), block_keys.end());
  blocked_ = block_keys.size() * 8 <= cell_key_.size();
  const std::size_t entries = blocked_ ? block_keys.size() : cell_key_.size();
  std::size_t table_size = 16;
  while (table_size < 2 * entries) table_size *= 2;
  table_mask_ = table_size - 1;
  table_.assign(table_size, Slot{kEmpty, 0, 0});
  auto insert = [&](uint64_t key, uint32_t begin, uint32_t end) {
    uint64_t h = mixBits(key) & table_mask_;
    while (table_[h].key != kEmpty) h = (h + 1) & table_mask_;
    table_[h] = Slot{key, begin, end};
  };
  if (!blocked_) {
    for (std::size_t c = 0; c < cell_key_.size(); ++c)
      insert(cell_key_[c], cell_begin_[c], cell_begin_[c + 1]);
    return;
  }
  // Block slots hold the block's number in `begin`; its cells' ranges lie in block_cells_.
  for (std::size_t b = 0; b < block_keys.size(); ++b)
    insert(block_keys[b], static_cast<uint32_t>(b), 0);
  // Empty ranges, then each cell fills its own entry: in parallel.
  block_cells_.resize(block_keys.size() * kBlockCells);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, block_cells_.size(), 1 << 16),
                    [&](const auto& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k) block_cells_[k] = Range{};
                    });
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, cell_key_.size(), 1 << 14), [&](const auto& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
          const int64_t x = unpack(cell_key_[c], 0), y = unpack(cell_key_[c], 1),
                        z = unpack(cell_key_[c], 2);
          const auto b = static_cast<std::size_t>(
              std::lower_bound(block_keys.begin(), block_keys.end(), blockKey(x, y, z)) -
              block_keys.begin());
          block_cells_[b * kBlockCells + localCell(x, y, z)] = {cell_begin_[c], cell_begin_[c + 1]};
        }
      });
}

MapIndex::Range MapIndex::findCell(int64_t x, int64_t y, int64_t z, BlockMemo* memo) const {
  if (x < lo_[0] || x > hi_[0] || y < lo_[1] || y > hi_[1] || z < lo_[2] || z > hi_[2]) return {};
  const uint64_t key = blocked_ ? blockKey(x, y, z) : pack(x, y, z);
  if (blocked_ && memo && memo->key == key)
    return memo->block ? memo->block[localCell(x, y, z)] : Range{};
  for (uint64_t h = mixBits(key) & table_mask_;; h = (h + 1) & table_mask_) {
    const Slot& slot = table_[h];  // key and range (or block) in one cache line
    if (slot.key == key) {
      if (!blocked_) return {slot.begin, slot.end};
      const Range* block = block_cells_.data() + std::size_t{slot.begin} * kBlockCells;
      if (memo) *memo = {key, block};
      return block[localCell(x, y, z)];
    }
    if (slot.key == kEmpty) {
      if (blocked_ && memo) *memo = {key, nullptr};
      return {};
    }
  }
}

const MapIndex::Range* MapIndex::findBlock(uint64_t block_key) const {
  for (uint64_t h = mixBits(block_key) & table_mask_;; h = (h + 1) & table_mask_) {
    const Slot& slot = table_[h];
    if (slot.key == block_key) return block_cells_.data() + std::size_t{slot.begin} * kBlockCells;
    if (slot.key == kEmpty) return nullptr;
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

void MapIndex::requireLookups() const {
  if (table_.empty())
    throw std::logic_error("MapIndex: built for grid walks only (Use::grid_walk), not for queries");
}

int MapIndex::nearest(const Eigen::Vector3f& p, float max_dist_m, float* distance_sq_out) const {
  Cursor cursor;
  return nearest(p, max_dist_m, distance_sq_out, cursor);
}

int MapIndex::nearest(const Eigen::Vector3f& p, float max_dist_m, float* distance_sq_out,
                      Cursor& cursor) const {
  requireLookups();
  if (packed_.empty() || !(max_dist_m >= 0.f) || !p.allFinite()) return -1;
  float best_d2 = max_dist_m * max_dist_m;  // +inf for an unbounded search
  int best = -1;
  const float eps = 1e-4f * cell_m_;  // keeps the cell pruning conservative under rounding
  if (cursor.owner_ != this) cursor.owner_ = this, cursor.memo_ = BlockMemo{};
  BlockMemo& memo = cursor.memo_;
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
  bool scanned_around = false;  // p's cell and the 26 around it are done
  if (k_min == 0) {
    // p's own cell, then those of the 26 around it that may hold a better or tied point (most
    // searches end here: the next shell is a whole cell away).
    scanCell(findCell(c[0], c[1], c[2], &memo), p, best, best_d2);
    // Per axis the squared gap from p to the cell rows below and above its own (slightly
    // underestimated), and the offsets (-1, 0, +1) whose row may still hold a better or tied
    // point; most searches have none left here (the nearest point lies well inside the faces).
    float gap2[3][3];
    int offsets[3][3], count[3];
    for (int a = 0; a < 3; ++a) {
      const float lo = static_cast<float>(c[a]) * cell_m_;
      const float below = std::max(0.f, p[a] - lo - eps),
                  above = std::max(0.f, lo + cell_m_ - p[a] - eps);
      gap2[a][0] = below * below, gap2[a][1] = 0.f, gap2[a][2] = above * above;
      count[a] = 0;
      offsets[a][count[a]++] = 0;
      if (gap2[a][0] <= best_d2 && c[a] - 1 >= lo_[a]) offsets[a][count[a]++] = -1;
      if (gap2[a][2] <= best_d2 && c[a] + 1 <= hi_[a]) offsets[a][count[a]++] = 1;
    }
    // The neighbours those offsets make, each scanned while it may hold a better or tied point
    // (the answer does not depend on the order: ties go to the smaller index).
    if (count[0] + count[1] + count[2] > 3)
      for (int i = 0; i < count[0]; ++i)
        for (int j = 0; j < count[1]; ++j)
          for (int k = 0; k < count[2]; ++k) {
            const int dx = offsets[0][i], dy = offsets[1][j], dz = offsets[2][k];
            if ((dx | dy | dz) == 0 ||
                gap2[0][dx + 1] + gap2[1][dy + 1] + gap2[2][dz + 1] > best_d2)
              continue;
            scanCell(findCell(c[0] + dx, c[1] + dy, c[2] + dz, &memo), p, best, best_d2);
          }
    k_first = 2;
    scanned_around = true;
  }
  // A bounded search beyond the 27 cells: block by block (most blocks around a point far from
  // the map are empty and skipped whole), unless the next shell is already too far.
  const float next_gap = (scanned_around ? cell_m_ : 0.f) - eps;
  if (blocked_ && std::isfinite(best_d2) && !(next_gap > 0.f && next_gap * next_gap > best_d2) &&
      scanBlocks(p, c, scanned_around, best, best_d2))
    k_max = -1;  // no shells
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
          scanCell(findCell(q[0], q[1], q[2], &memo), p, best, best_d2);
        }
      }
  }
  if (best >= 0 && distance_sq_out) *distance_sq_out = best_d2;
  return best;
}

}  // namespace unilips::core
