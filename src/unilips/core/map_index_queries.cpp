// MapIndex queries other than nearest(): radius, the two-set nearest, grid walks.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "unilips/core/map_index.hpp"
#include "unilips/core/map_index_grid.hpp"

namespace unilips::core {

using grid::cellCoord;
using grid::kBits;
using grid::unpack;

void MapIndex::radius(const Eigen::Vector3f& p, float r_m, std::vector<int>& out) const {
  requireLookups();
  out.clear();
  if (packed_.empty() || !(r_m >= 0.f) || !std::isfinite(r_m) || !p.allFinite()) return;
  const float eps = 1e-4f * cell_m_, r2 = r_m * r_m;
  BlockMemo memo;
  int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo_[a], cellCoord(p[a] - r_m - eps, inv_cell_));
    hi[a] = std::min(hi_[a], cellCoord(p[a] + r_m + eps, inv_cell_));
  }
  for (int64_t x = lo[0]; x <= hi[0]; ++x)
    for (int64_t y = lo[1]; y <= hi[1]; ++y)
      for (int64_t z = lo[2]; z <= hi[2]; ++z) {
        const Range cell = findCell(x, y, z, &memo);
        for (uint32_t s = cell.begin; s < cell.end; ++s)
          if (packed_[s].distanceSq(p) <= r2) out.push_back(packed_[s].index);
      }
  std::sort(out.begin(), out.end());
}

MapIndex::NearestTwo MapIndex::nearestTwo(const Eigen::Vector3f& p, float r_m,
                                          const std::vector<uint8_t>& flags) const {
  requireLookups();
  NearestTwo out;
  if (packed_.empty() || !(r_m >= 0.f) || !std::isfinite(r_m) || !p.allFinite()) return out;
  if (flags.size() != packed_.size())
    throw std::invalid_argument("MapIndex::nearestTwo: one flag per point expected");
  const float eps = 1e-4f * cell_m_, r2 = r_m * r_m;
  BlockMemo memo;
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
    const Range cell = findCell(c.x, c.y, c.z, &memo);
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

uint64_t MapIndex::cellKeyOf(const Eigen::Vector3f& p, float cell_m) {
  const float inv_cell = 1.f / cell_m;  // as the constructor computes inv_cell_
  return grid::pack(cellCoord(p.x(), inv_cell), cellCoord(p.y(), inv_cell),
                    cellCoord(p.z(), inv_cell));
}

void MapIndex::neighbourCells(std::size_t cell,
                              std::vector<std::pair<uint32_t, uint32_t>>& out) const {
  requireLookups();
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

}  // namespace unilips::core
