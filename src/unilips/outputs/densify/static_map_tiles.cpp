#include "unilips/outputs/densify/static_map_tiles.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace unilips::densify {
namespace {

constexpr int64_t kTileLimit = int64_t{1} << 30;  // tile indices are clamped to +-2^30

int64_t tileIndex(double coordinate, double inv_tile) {
  const double f = std::floor(coordinate * inv_tile);
  return static_cast<int64_t>(
      std::clamp(f, -static_cast<double>(kTileLimit), static_cast<double>(kTileLimit)));
}

// Lexicographic in (ix, iy): the tiles of one ix column with consecutive iy are contiguous.
int64_t tileKey(int64_t ix, int64_t iy) {
  return ix * (int64_t{1} << 32) + (iy + (int64_t{1} << 31));
}

// Squared distance on the x-y plane from (x, y) to the square tile (ix, iy).
double tileDistance2(int64_t ix, int64_t iy, double tile, double x, double y) {
  const double x0 = static_cast<double>(ix) * tile, y0 = static_cast<double>(iy) * tile;
  const double dx = std::max({x0 - x, 0.0, x - (x0 + tile)});
  const double dy = std::max({y0 - y, 0.0, y - (y0 + tile)});
  return dx * dx + dy * dy;
}

// Block key inside tile (ix, iy): (column, row) of block_m squares, then the height layer.
int64_t blockKey(const Eigen::Vector3f& p, int64_t ix, int64_t iy, double tile, double block) {
  const auto per_side = static_cast<int64_t>(std::ceil(tile / block - 1e-9));
  const auto local = [&](double v, int64_t i) {
    return std::clamp(static_cast<int64_t>(std::floor((v - static_cast<double>(i) * tile) / block)),
                      int64_t{0}, per_side - 1);
  };
  const int64_t layer =
      std::clamp(static_cast<int64_t>(std::floor(p.z() / block)), -kTileLimit, kTileLimit);
  return (local(p.x(), ix) * per_side + local(p.y(), iy)) * (int64_t{1} << 32) +
         (layer + (int64_t{1} << 31));
}

}  // namespace

StaticMapTiles::StaticMapTiles(std::vector<Eigen::Vector3f> points, std::vector<uint16_t> labels,
                               double tile_m, double block_m)
    : StaticMapTiles(points, labels, std::vector<uint8_t>{}, tile_m, block_m) {}

StaticMapTiles::StaticMapTiles(const std::vector<Eigen::Vector3f>& points,
                               const std::vector<uint16_t>& labels,
                               const std::vector<uint8_t>& keep, double tile_m, double block_m)
    : tile_m_(tile_m) {
  if (!(tile_m > 0.0) || !(block_m > 0.0))
    throw std::invalid_argument("StaticMapTiles: tile_m and block_m must be > 0");
  if (!labels.empty() && labels.size() != points.size())
    throw std::invalid_argument("StaticMapTiles: one label per point expected");
  if (!keep.empty() && keep.size() != points.size())
    throw std::invalid_argument("StaticMapTiles: one keep flag per point expected");
  if (points.size() >= std::numeric_limits<uint32_t>::max())
    throw std::invalid_argument("StaticMapTiles: too many points");
  const double inv_tile = 1.0 / tile_m;

  // The points sorted by (tile, block, index), as a sort of 24-byte keys of every point would
  // order them, in 4 bytes a point: a bucket per tile (indices in order), then each tile's
  // indices sorted by block. Non-finite points and points not kept are left out.
  const auto taken = [&](std::size_t i) {
    return (keep.empty() || keep[i] != 0) && points[i].allFinite();
  };
  const auto keyOf = [&](const Eigen::Vector3f& p) {
    return tileKey(tileIndex(p.x(), inv_tile), tileIndex(p.y(), inv_tile));
  };
  // Points along a drive come in runs of one tile: the last tile's slot is looked up first.
  std::unordered_map<int64_t, uint32_t> slot_of;
  std::vector<uint32_t> count;  // per slot (tiles in order of first appearance)
  {
    int64_t last = 0;
    uint32_t last_slot = std::numeric_limits<uint32_t>::max();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!taken(i)) continue;
      const int64_t key = keyOf(points[i]);
      if (key != last || last_slot == std::numeric_limits<uint32_t>::max()) {
        const auto [it, fresh] = slot_of.try_emplace(key, static_cast<uint32_t>(count.size()));
        if (fresh) count.push_back(0);
        last = key, last_slot = it->second;
      }
      ++count[last_slot];
    }
  }
  // Tiles in key order; each slot's first sorted point.
  tile_keys_.reserve(slot_of.size());
  for (const auto& [key, slot] : slot_of) tile_keys_.push_back(key);
  std::sort(tile_keys_.begin(), tile_keys_.end());
  std::vector<std::size_t> tile_begin(tile_keys_.size() + 1, 0), next(count.size());
  for (std::size_t k = 0; k < tile_keys_.size(); ++k) {
    const uint32_t slot = slot_of.at(tile_keys_[k]);
    next[slot] = tile_begin[k];
    tile_begin[k + 1] = tile_begin[k] + count[slot];
  }
  original_.resize(tile_begin.back());
  {
    int64_t last = 0;
    std::size_t* last_next = nullptr;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!taken(i)) continue;
      const int64_t key = keyOf(points[i]);
      if (key != last || !last_next) last = key, last_next = &next[slot_of.at(key)];
      original_[(*last_next)++] = static_cast<uint32_t>(i);
    }
  }
  // Inside each tile, by block (then index: the bucket holds them in index order); the blocks'
  // first points, relative to the tile's.
  std::vector<std::vector<uint32_t>> block_starts(tile_keys_.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tile_keys_.size(), 1), [&](const auto& r) {
    std::vector<std::pair<int64_t, uint32_t>> keyed;
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const int64_t ix = tile_keys_[k] >> 32;
      const int64_t iy = tile_keys_[k] - ix * (int64_t{1} << 32) - (int64_t{1} << 31);
      keyed.clear();
      for (std::size_t o = tile_begin[k]; o < tile_begin[k + 1]; ++o)
        keyed.emplace_back(blockKey(points[original_[o]], ix, iy, tile_m, block_m), original_[o]);
      std::sort(keyed.begin(), keyed.end());
      for (std::size_t o = 0; o < keyed.size(); ++o) {
        original_[tile_begin[k] + o] = keyed[o].second;
        if (o == 0 || keyed[o].first != keyed[o - 1].first)
          block_starts[k].push_back(static_cast<uint32_t>(o));
      }
    }
  });
  x_.resize(original_.size()), y_.resize(original_.size()), z_.resize(original_.size());
  labels_.resize(original_.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, original_.size(), 16384),
                    [&](const auto& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k) {
                        const uint32_t i = original_[k];
                        x_[k] = points[i].x(), y_[k] = points[i].y(), z_[k] = points[i].z();
                        labels_[k] = labels.empty() ? uint16_t{0} : labels[i];
                      }
                    });
  for (std::size_t k = 0; k < tile_keys_.size(); ++k) {
    tile_block_.push_back(static_cast<uint32_t>(blocks_.size()));
    for (uint32_t o : block_starts[k])
      blocks_.push_back(Block{static_cast<uint32_t>(tile_begin[k] + o), Eigen::Vector3f::Zero(),
                              0.f, Eigen::Vector3f::Zero()});
  }
  tile_block_.push_back(static_cast<uint32_t>(blocks_.size()));
  // Each block's bounding sphere: the centre of its points' box, the farthest point from it.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks_.size(), 1024), [&](const auto& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      Eigen::Vector3f lo = point(blocks_[b].begin), hi = lo;
      for (uint32_t k = blocks_[b].begin; k < blockEnd(b); ++k) {
        lo = lo.cwiseMin(point(k));
        hi = hi.cwiseMax(point(k));
      }
      const Eigen::Vector3d centre = 0.5 * (lo.cast<double>() + hi.cast<double>());
      double radius = 0;
      for (uint32_t k = blocks_[b].begin; k < blockEnd(b); ++k)
        radius = std::max(radius, (point(k).cast<double>() - centre).norm());
      blocks_[b].centre = centre.cast<float>();
      // The float centre moved by at most half an ulp per coordinate (2^-24 of its largest):
      // the margin covers that, far from the origin too.
      const double margin = 1e-4 + 1.2e-7 * centre.cwiseAbs().maxCoeff();
      blocks_[b].radius_m = static_cast<float>(radius * (1 + 1e-6) + margin);
      const Eigen::Vector3d half = 0.5 * (hi.cast<double>() - lo.cast<double>());
      blocks_[b].half_extent_m = ((half * (1 + 1e-6)).array() + margin).matrix().cast<float>();
    }
  });
}

std::vector<std::size_t> StaticMapTiles::tilesInRange(const Eigen::Vector3d& t, double r) const {
  std::vector<std::size_t> tiles;
  const double inv_tile = 1.0 / tile_m_;
  const int64_t iy_lo = tileIndex(t.y() - r, inv_tile), iy_hi = tileIndex(t.y() + r, inv_tile);
  for (int64_t ix = tileIndex(t.x() - r, inv_tile); ix <= tileIndex(t.x() + r, inv_tile); ++ix) {
    auto it = std::lower_bound(tile_keys_.begin(), tile_keys_.end(), tileKey(ix, iy_lo));
    const int64_t last = tileKey(ix, iy_hi);
    for (; it != tile_keys_.end() && *it <= last; ++it) {
      const int64_t iy = *it - ix * (int64_t{1} << 32) - (int64_t{1} << 31);
      if (tileDistance2(ix, iy, tile_m_, t.x(), t.y()) <= r * r)
        tiles.push_back(static_cast<std::size_t>(it - tile_keys_.begin()));
    }
  }
  return tiles;
}

MapCrop StaticMapTiles::gather(const Eigen::Isometry3d& T_world_lidar, double max_range_m) const {
  MapCrop crop;
  if (!(max_range_m >= 0.0) || x_.empty()) return crop;
  const Eigen::Vector3d t = T_world_lidar.translation();
  const Eigen::Matrix3d R_lidar_world = T_world_lidar.rotation().transpose();
  const double r2 = max_range_m * max_range_m;
  const std::vector<std::size_t> tiles = tilesInRange(t, max_range_m);

  // Per tile: the points in range, then concatenated in tile order.
  std::vector<std::vector<uint32_t>> hits(tiles.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1), [&](const auto& r) {
    for (std::size_t j = r.begin(); j != r.end(); ++j) {
      const uint32_t end = blockBegin(tile_block_[tiles[j] + 1]);
      for (uint32_t k = blockBegin(tile_block_[tiles[j]]); k < end; ++k)
        if ((point(k).cast<double>() - t).squaredNorm() <= r2) hits[j].push_back(k);
    }
  });
  std::vector<std::size_t> offset(tiles.size() + 1, 0);
  for (std::size_t j = 0; j < tiles.size(); ++j) offset[j + 1] = offset[j] + hits[j].size();
  crop.points_sensor.resize(offset.back());
  crop.labels.resize(offset.back());
  crop.indices.resize(offset.back());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1), [&](const auto& r) {
    for (std::size_t j = r.begin(); j != r.end(); ++j) {
      std::size_t o = offset[j];
      for (uint32_t k : hits[j]) {
        const Eigen::Vector3d d = point(k).cast<double>() - t;
        crop.points_sensor[o] = (R_lidar_world * d).cast<float>();
        crop.labels[o] = labels_[k];
        crop.indices[o] = original_[k];
        ++o;
      }
    }
  });
  return crop;
}

}  // namespace unilips::densify
