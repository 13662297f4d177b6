// MapIndex queries other than nearest(): radius, the two-set nearest, grid walks.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "unilips/core/map_index.hpp"
#include "unilips/core/map_index_grid.hpp"

namespace unilips::core {

using grid::cellCoord;
using grid::kBits;
using grid::kBlockBits;
using grid::localCell;
using grid::pack;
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

std::size_t MapIndex::countWithin(const Eigen::Vector3f& p, float r_m,
                                  std::size_t max_count) const {
  requireLookups();
  if (packed_.empty() || max_count == 0 || !(r_m >= 0.f) || !std::isfinite(r_m) || !p.allFinite())
    return 0;
  const float eps = 1e-4f * cell_m_, r2 = r_m * r_m;
  BlockMemo memo;
  int64_t lo[3], hi[3], own[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo_[a], cellCoord(p[a] - r_m - eps, inv_cell_));
    hi[a] = std::min(hi_[a], cellCoord(p[a] + r_m + eps, inv_cell_));
    own[a] = cellCoord(p[a], inv_cell_);
  }
  std::size_t count = 0;
  const auto scan = [&](int64_t x, int64_t y, int64_t z) {
    const Range cell = findCell(x, y, z, &memo);
    for (uint32_t s = cell.begin; s < cell.end && count < max_count; ++s)
      count += packed_[s].distanceSq(p) <= r2 ? 1 : 0;
    return count >= max_count;
  };
  if (scan(own[0], own[1], own[2])) return count;
  for (int64_t x = lo[0]; x <= hi[0]; ++x)
    for (int64_t y = lo[1]; y <= hi[1]; ++y)
      for (int64_t z = lo[2]; z <= hi[2]; ++z)
        if ((x != own[0] || y != own[1] || z != own[2]) && scan(x, y, z)) return count;
  return count;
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

bool MapIndex::scanBlocks(const Eigen::Vector3f& p, const int64_t (&c)[3], bool skip_around,
                          int& best, float& best_d2) const {
  const float eps = 1e-4f * cell_m_;
  // Every cell within sqrt(best_d2) of p lies in these cell bounds (a margin for rounding).
  const float reach = std::sqrt(best_d2) * (1.f + 1e-6f) + eps;
  int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo_[a], cellCoord(p[a] - reach, inv_cell_));
    hi[a] = std::min(hi_[a], cellCoord(p[a] + reach, inv_cell_));
    if (lo[a] > hi[a]) return true;
  }
  // Squared gap from p to the cell span [first, last] along axis a, slightly underestimated.
  const auto gap2 = [&](int a, int64_t first, int64_t last) {
    const float l = static_cast<float>(first) * cell_m_, h = static_cast<float>(last + 1) * cell_m_;
    const float d = std::max(0.f, std::max(l - p[a], p[a] - h) - eps);
    return d * d;
  };
  struct Near {
    float d2;
    int64_t b[3];
  };
  constexpr int kMaxBlocks = 64;  // up to 4 blocks per axis (1.2 m blocks: a 1 m reach spans 3)
  Near blocks[kMaxBlocks];
  int count = 0;
  const int64_t b_lo[3] = {lo[0] >> kBlockBits, lo[1] >> kBlockBits, lo[2] >> kBlockBits};
  const int64_t b_hi[3] = {hi[0] >> kBlockBits, hi[1] >> kBlockBits, hi[2] >> kBlockBits};
  if ((b_hi[0] - b_lo[0] + 1) * (b_hi[1] - b_lo[1] + 1) * (b_hi[2] - b_lo[2] + 1) > kMaxBlocks)
    return false;  // a long reach: the shells find the near points first
  constexpr int64_t kSide = int64_t{1} << kBlockBits;
  for (int64_t bx = b_lo[0]; bx <= b_hi[0]; ++bx)
    for (int64_t by = b_lo[1]; by <= b_hi[1]; ++by)
      for (int64_t bz = b_lo[2]; bz <= b_hi[2]; ++bz) {
        const float d2 = gap2(0, bx * kSide, bx * kSide + kSide - 1) +
                         gap2(1, by * kSide, by * kSide + kSide - 1) +
                         gap2(2, bz * kSide, bz * kSide + kSide - 1);
        if (d2 > best_d2) continue;
        int k = count++;  // insertion sort by gap
        for (; k > 0 && blocks[k - 1].d2 > d2; --k) blocks[k] = blocks[k - 1];
        blocks[k] = {d2, {bx, by, bz}};
      }
  for (int k = 0; k < count && blocks[k].d2 <= best_d2; ++k) {
    const int64_t* b = blocks[k].b;
    const Range* cells = findBlock(pack(b[0], b[1], b[2]));
    if (!cells) continue;
    const int64_t x0 = std::max(lo[0], b[0] * kSide),
                  x1 = std::min(hi[0], b[0] * kSide + kSide - 1);
    const int64_t y0 = std::max(lo[1], b[1] * kSide),
                  y1 = std::min(hi[1], b[1] * kSide + kSide - 1);
    const int64_t z0 = std::max(lo[2], b[2] * kSide),
                  z1 = std::min(hi[2], b[2] * kSide + kSide - 1);
    for (int64_t x = x0; x <= x1; ++x)
      for (int64_t y = y0; y <= y1; ++y)
        for (int64_t z = z0; z <= z1; ++z) {
          const Range cell = cells[localCell(x, y, z)];
          if (cell.begin == cell.end ||
              (skip_around && std::abs(x - c[0]) <= 1 && std::abs(y - c[1]) <= 1 &&
               std::abs(z - c[2]) <= 1) ||
              gap2(0, x, x) + gap2(1, y, y) + gap2(2, z, z) > best_d2)
            continue;
          scanCell(cell, p, best, best_d2);
        }
  }
  return true;
}

int64_t MapIndex::keyOffset(int dx, int dy, int dz) {
  return (static_cast<int64_t>(dx) << (2 * kBits)) + (static_cast<int64_t>(dy) << kBits) + dz;
}

uint64_t MapIndex::cellKeyOf(const Eigen::Vector3f& p, float cell_m) {
  const float inv_cell = 1.f / cell_m;  // as the constructor computes inv_cell_
  const int64_t x = cellCoord(p.x(), inv_cell), y = cellCoord(p.y(), inv_cell),
                z = cellCoord(p.z(), inv_cell);
  if (!p.allFinite() || std::max({x, y, z}) > grid::kLimit || std::min({x, y, z}) < -grid::kLimit)
    throw std::invalid_argument("MapIndex::cellKeyOf: a point outside the grid range");
  return pack(x, y, z);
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
