#include "unilips/mapping/free_space.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "unilips/core/hash.hpp"
#include "unilips/dynamics/range_image.hpp"

namespace unilips::mapping {
namespace {

// Cell key -> index in order of first appearance, open addressing with linear probing (at most
// half full): ground cells and tiles are looked up once or twice per map point, where
// std::unordered_map chased a node (and allocated one per cell).
class CellIndex {
 public:
  static constexpr uint32_t kNone = ~uint32_t{0};
  static uint64_t key(int64_t x, int64_t y) {
    return static_cast<uint64_t>(x) << 32 ^ static_cast<uint32_t>(y);
  }

  // The index of `key`; a new key gets size() (and `fresh` is set).
  uint32_t findOrAdd(uint64_t key, bool& fresh) {
    if (2 * (keys_.size() + 1) > slots_.size()) grow();
    Slot* s = probe(key);
    fresh = s->index == kNone;
    if (fresh) {
      *s = Slot{key, static_cast<uint32_t>(keys_.size())};
      keys_.push_back(key);
    }
    return s->index;
  }
  uint32_t find(uint64_t key) const { return const_cast<CellIndex*>(this)->probe(key)->index; }
  const std::vector<uint64_t>& keys() const { return keys_; }  // by index

 private:
  struct Slot {
    uint64_t key = 0;
    uint32_t index = kNone;
  };
  Slot* probe(uint64_t key) {
    for (uint64_t h = core::mixBits(key) & (slots_.size() - 1);; h = (h + 1) & (slots_.size() - 1))
      if (slots_[h].index == kNone || slots_[h].key == key) return &slots_[h];
  }
  void grow() {
    slots_.assign(std::max<std::size_t>(1024, 2 * slots_.size()), Slot{});
    for (uint32_t i = 0; i < keys_.size(); ++i) *probe(keys_[i]) = Slot{keys_[i], i};
  }
  std::vector<Slot> slots_;
  std::vector<uint64_t> keys_;
};

// Per map point: true when it lies within ground_height_m of the lowest map point of the 3x3
// ground cells around it (world z up).
std::vector<uint8_t> groundPoints(const std::vector<Eigen::Vector3f>& pts,
                                  const FreeSpaceConfig& c) {
  CellIndex cells;
  std::vector<float> lowest;                  // per cell
  std::vector<uint32_t> cell_of(pts.size());  // per point
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto cx = static_cast<int>(std::floor(pts[i].x() / c.ground_cell_m));
    const auto cy = static_cast<int>(std::floor(pts[i].y() / c.ground_cell_m));
    bool fresh = false;
    cell_of[i] = cells.findOrAdd(CellIndex::key(cx, cy), fresh);
    if (fresh)
      lowest.push_back(pts[i].z());
    else
      lowest[cell_of[i]] = std::min(lowest[cell_of[i]], pts[i].z());
  }
  // The floor of each occupied cell (lowest over its 3x3 cells), once per cell, not per point.
  std::vector<float> floor_of(lowest.size());
  for (std::size_t k = 0; k < lowest.size(); ++k) {
    const auto cx = static_cast<int>(cells.keys()[k] >> 32);
    const auto cy = static_cast<int>(static_cast<uint32_t>(cells.keys()[k]));
    float floor = std::numeric_limits<float>::max();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const uint32_t j = cells.find(CellIndex::key(cx + dx, cy + dy));
        if (j != CellIndex::kNone) floor = std::min(floor, lowest[j]);
      }
    floor_of[k] = floor;
  }
  std::vector<uint8_t> ground(pts.size(), 0);
  for (std::size_t i = 0; i < pts.size(); ++i)
    ground[i] = pts[i].z() <= floor_of[cell_of[i]] + c.ground_height_m;
  return ground;
}

// The tested (non-ground) map points grouped by square tiles of the ground plane, each with the
// bounding box of its points, so that a scan skips the tiles beyond its range band. Tiles come
// in order of first appearance, points in map order within a tile (no count depends on either).
struct Tiles {
  static constexpr double kSize = 8.0;  // tile edge, m
  std::vector<uint32_t> point;          // point indices, tile after tile
  std::vector<uint32_t> begin;          // per tile: first entry in `point`; one extra = size
  std::vector<Eigen::AlignedBox3d> box;
};

Tiles tilesOf(const std::vector<Eigen::Vector3f>& pts, const std::vector<uint8_t>& ground) {
  CellIndex index;
  std::vector<uint32_t> tile_of(pts.size(), CellIndex::kNone);
  std::vector<uint32_t> count;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (ground[i]) continue;
    const auto tx = static_cast<int64_t>(std::floor(pts[i].x() / Tiles::kSize));
    const auto ty = static_cast<int64_t>(std::floor(pts[i].y() / Tiles::kSize));
    bool fresh = false;
    tile_of[i] = index.findOrAdd(CellIndex::key(tx, ty), fresh);
    if (fresh) count.push_back(0);
    ++count[tile_of[i]];
  }
  Tiles t;
  t.begin.assign(count.size() + 1, 0);
  for (std::size_t k = 0; k < count.size(); ++k) t.begin[k + 1] = t.begin[k] + count[k];
  t.point.resize(t.begin.back());
  t.box.resize(count.size());
  std::vector<uint32_t> next(t.begin.begin(), t.begin.end() - 1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (tile_of[i] == CellIndex::kNone) continue;
    const uint32_t e = next[tile_of[i]]++;
    t.point[e] = static_cast<uint32_t>(i);
    t.box[tile_of[i]].extend(pts[i].cast<double>());
  }
  return t;
}

// Per tested point (entries of tiles.point), how many of the tested scans saw through it.
void countConflicts(const std::vector<Eigen::Vector3f>& points, const Tiles& tiles,
                    const core::ScanSource& scans, const std::vector<Eigen::Isometry3d>& poses,
                    const FreeSpaceConfig& c, std::vector<uint16_t>& conflicts) {
  dynamics::RangeImageConfig ric;
  ric.res_deg = c.range_image_res_deg;
  ric.neighbourhood_px = c.range_image_neighbourhood_px;
  const float lo = c.min_range_m * c.min_range_m, hi = c.max_range_m * c.max_range_m;
  // A tile whose box lies this much beyond the range band holds no point the band admits
  // (float rounding of the points' ranges is far below it), m.
  constexpr double kSlack = 0.05;
  constexpr uint32_t kAhead = 16;
  const std::size_t stride = static_cast<std::size_t>(std::max(1, c.scan_stride));
  std::vector<std::size_t> tested;  // the scans that test
  for (std::size_t s = 0; s < scans.size(); s += stride) tested.push_back(s);
  // Range images of a block of scans in parallel, then each scan's tiles in parallel (each
  // point is counted by one task per scan: no races, and counts do not depend on the order).
  constexpr std::size_t kBlock = 8;
  std::vector<dynamics::RangeImage> images(kBlock);
  std::vector<uint32_t> near;  // tiles within a scan's range band
  for (std::size_t first = 0; first < tested.size(); first += kBlock) {
    const std::size_t last = std::min(tested.size(), first + kBlock);
    tbb::parallel_for(first, last, [&](std::size_t k) {
      core::PointCloud cloud;
      cloud.xyz = *scans.scan(tested[k]);
      images[k - first] = dynamics::buildRangeImage(cloud, ric);
    });
    for (std::size_t k = first; k < last; ++k) {
      const std::size_t s = tested[k];
      const dynamics::RangeImage& image = images[k - first];
      const Eigen::Isometry3f T_scan_world = poses[s].inverse().cast<float>();
      const Eigen::Vector3d origin = poses[s].translation();
      near.clear();
      for (std::size_t t = 0; t < tiles.box.size(); ++t) {
        const double d_min = tiles.box[t].exteriorDistance(origin);
        const double d_max = (tiles.box[t].max() - tiles.box[t].min()).norm() + d_min;
        if (d_min > c.max_range_m + kSlack || d_max < c.min_range_m - kSlack) continue;
        near.push_back(static_cast<uint32_t>(t));
      }
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, near.size(), 4), [&](const auto& r) {
        // A tile's points in the band, in the scan's frame, looked up in its range image
        // together (RangeImage::atMany, several at a time).
        std::vector<uint32_t> at;
        std::vector<float> x, y, z, range, seen;
        for (std::size_t q = r.begin(); q != r.end(); ++q) {
          at.clear(), x.clear(), y.clear(), z.clear(), range.clear();
          for (uint32_t e = tiles.begin[near[q]]; e < tiles.begin[near[q] + 1]; ++e) {
            // The points are read through their indices: most reads miss the cache, so the
            // point kAhead entries on is asked for now (a copy of the points in tile order
            // would cost 12 bytes a point, 100 MB on a 1000-frame log).
            if (e + kAhead < tiles.point.size())
              __builtin_prefetch(&points[tiles.point[e + kAhead]]);
            const Eigen::Vector3f p = T_scan_world * points[tiles.point[e]];
            const float r2 = p.squaredNorm();
            if (r2 < lo || r2 > hi) continue;
            at.push_back(e);
            x.push_back(p.x()), y.push_back(p.y()), z.push_back(p.z());
            range.push_back(std::sqrt(r2));
          }
          seen.resize(at.size());
          image.atMany(x.data(), y.data(), z.data(), at.size(), seen.data());
          for (std::size_t j = 0; j < at.size(); ++j)
            if (seen[j] > range[j] + c.margin_m + c.margin_per_m * range[j]) ++conflicts[at[j]];
        }
      });
    }
  }
}

}  // namespace

FreeSpaceResult removeSeenThrough(StaticMap& map, const core::ScanSource& scans,
                                  const std::vector<Eigen::Isometry3d>& poses,
                                  const FreeSpaceConfig& c) {
  FreeSpaceResult result;
  const std::size_t n = map.points.size();
  if (n == 0 || scans.size() == 0) return result;
  const std::vector<uint8_t> ground = groundPoints(map.points, c);
  const Tiles tiles = tilesOf(map.points, ground);
  std::vector<uint16_t> conflicts(tiles.point.size(), 0);  // per entry of tiles.point
  countConflicts(map.points, tiles, scans, poses, c, conflicts);
  // Back to map order (ground points are never tested: no conflicts).
  std::vector<uint16_t> conflicts_of(n, 0);
  for (std::size_t e = 0; e < conflicts.size(); ++e) conflicts_of[tiles.point[e]] = conflicts[e];
  // Compacted in place (a second copy of the map would double its memory).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ground[i]) ++result.tested;
    const auto observed = static_cast<float>(map.observations[i]);
    if (conflicts_of[i] >= c.min_conflicts &&
        conflicts_of[i] * std::max(1, c.scan_stride) >= c.conflict_ratio * observed) {
      ++result.removed;
      continue;
    }
    map.points[kept] = map.points[i];
    map.observations[kept] = map.observations[i];
    ++kept;
  }
  map.points.resize(kept);
  map.observations.resize(kept);
  return result;
}

}  // namespace unilips::mapping
