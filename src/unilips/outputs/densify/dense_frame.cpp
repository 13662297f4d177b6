#include "unilips/outputs/densify/dense_frame.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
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

// Appends the points of `src` flagged in mask[offset + i] to `out` with the given source.
void appendVisible(const std::vector<Eigen::Vector3f>& src, const std::vector<uint16_t>& labels,
                   const std::vector<uint8_t>& mask, std::size_t offset, PointSource source,
                   DenseFrame& out) {
  for (std::size_t i = 0; i < src.size(); ++i) {
    if (!mask[offset + i]) continue;
    out.points.push_back(src[i]);
    out.intensity.push_back(0.f);
    out.labels.push_back(labels[i]);
    out.source.push_back(static_cast<uint8_t>(source));
  }
}

}  // namespace

StaticMapTiles::StaticMapTiles(std::vector<Eigen::Vector3f> points, std::vector<uint16_t> labels,
                               double tile_m)
    : tile_m_(tile_m) {
  if (!(tile_m > 0.0)) throw std::invalid_argument("StaticMapTiles: tile_m must be > 0");
  if (!labels.empty() && labels.size() != points.size())
    throw std::invalid_argument("StaticMapTiles: one label per point expected");
  if (points.size() >= std::numeric_limits<uint32_t>::max())
    throw std::invalid_argument("StaticMapTiles: too many points");
  const double inv_tile = 1.0 / tile_m;

  // (tile key, original index) of every finite point, sorted: tiles become contiguous runs.
  std::vector<std::pair<int64_t, uint32_t>> keyed(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16384), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Eigen::Vector3f& p = points[i];
      const bool finite = p.allFinite();
      keyed[i] = {finite ? tileKey(tileIndex(p.x(), inv_tile), tileIndex(p.y(), inv_tile))
                         : std::numeric_limits<int64_t>::max(),
                  static_cast<uint32_t>(i)};
    }
  });
  tbb::parallel_sort(keyed.begin(), keyed.end());
  while (!keyed.empty() && keyed.back().first == std::numeric_limits<int64_t>::max())
    keyed.pop_back();  // non-finite points are dropped

  points_.resize(keyed.size());
  labels_.resize(keyed.size());
  original_.resize(keyed.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keyed.size(), 16384), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const uint32_t i = keyed[k].second;
      points_[k] = points[i];
      labels_[k] = labels.empty() ? uint16_t{0} : labels[i];
      original_[k] = i;
    }
  });
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      tile_keys_.push_back(keyed[k].first);
      tile_begin_.push_back(static_cast<uint32_t>(k));
    }
  }
  tile_begin_.push_back(static_cast<uint32_t>(keyed.size()));
}

MapCrop StaticMapTiles::gather(const Eigen::Isometry3d& T_world_lidar, double max_range_m) const {
  MapCrop crop;
  if (!(max_range_m >= 0.0) || points_.empty()) return crop;
  const Eigen::Vector3d t = T_world_lidar.translation();
  const Eigen::Matrix3d R_lidar_world = T_world_lidar.rotation().transpose();
  const double inv_tile = 1.0 / tile_m_, r2 = max_range_m * max_range_m;

  // Tiles meeting the disc of radius max_range_m around the sensor on the x-y plane.
  std::vector<std::size_t> tiles;
  const int64_t iy_lo = tileIndex(t.y() - max_range_m, inv_tile);
  const int64_t iy_hi = tileIndex(t.y() + max_range_m, inv_tile);
  for (int64_t ix = tileIndex(t.x() - max_range_m, inv_tile);
       ix <= tileIndex(t.x() + max_range_m, inv_tile); ++ix) {
    auto it = std::lower_bound(tile_keys_.begin(), tile_keys_.end(), tileKey(ix, iy_lo));
    const int64_t last = tileKey(ix, iy_hi);
    for (; it != tile_keys_.end() && *it <= last; ++it) {
      const int64_t iy = *it - ix * (int64_t{1} << 32) - (int64_t{1} << 31);
      if (tileDistance2(ix, iy, tile_m_, t.x(), t.y()) <= r2)
        tiles.push_back(static_cast<std::size_t>(it - tile_keys_.begin()));
    }
  }

  // Per tile: the points in range, then concatenated in tile order.
  std::vector<std::vector<uint32_t>> hits(tiles.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1), [&](const auto& r) {
    for (std::size_t j = r.begin(); j != r.end(); ++j) {
      for (uint32_t k = tile_begin_[tiles[j]]; k < tile_begin_[tiles[j] + 1]; ++k)
        if ((points_[k].cast<double>() - t).squaredNorm() <= r2) hits[j].push_back(k);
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
        const Eigen::Vector3d d = points_[k].cast<double>() - t;
        crop.points_sensor[o] = (R_lidar_world * d).cast<float>();
        crop.labels[o] = labels_[k];
        crop.indices[o] = original_[k];
        ++o;
      }
    }
  });
  return crop;
}

DenseFrame densifyFrame(const StaticMapTiles& map, const Eigen::Isometry3d& T_world_lidar,
                        const std::vector<Eigen::Vector3f>& raw_points,
                        const std::vector<float>& raw_intensity,
                        const std::vector<uint16_t>& raw_labels,
                        const std::vector<PlacedObject>& objects, const DenseFrameConfig& config) {
  const std::size_t n_raw = raw_points.size();
  if ((!raw_intensity.empty() && raw_intensity.size() != n_raw) ||
      (!raw_labels.empty() && raw_labels.size() != n_raw))
    throw std::invalid_argument("densifyFrame: one intensity and label per raw point expected");

  const MapCrop crop = map.gather(T_world_lidar, config.max_range_m);
  std::vector<Eigen::Vector3f> object_points;
  std::vector<uint16_t> object_labels;
  const double r2 = config.max_range_m * config.max_range_m;
  for (const PlacedObject& o : objects) {
    for (const Eigen::Vector3f& p : o.points_object) {
      const Eigen::Vector3d q = o.T_sensor_object * p.cast<double>();
      if (!(q.squaredNorm() <= r2)) continue;
      object_points.push_back(q.cast<float>());
      object_labels.push_back(o.label);
    }
  }

  // Everything takes part in r_min; only the mask of map and object points is used.
  std::vector<Eigen::Vector3f> all;
  all.reserve(n_raw + crop.points_sensor.size() + object_points.size());
  all.insert(all.end(), raw_points.begin(), raw_points.end());
  all.insert(all.end(), crop.points_sensor.begin(), crop.points_sensor.end());
  all.insert(all.end(), object_points.begin(), object_points.end());
  const std::vector<uint8_t> visible = visibleMask(all, config.culling);

  DenseFrame out;
  out.points = raw_points;
  out.intensity = raw_intensity.empty() ? std::vector<float>(n_raw, 0.f) : raw_intensity;
  out.labels = raw_labels.empty() ? std::vector<uint16_t>(n_raw, 0) : raw_labels;
  out.source.assign(n_raw, static_cast<uint8_t>(PointSource::raw));
  const std::size_t kept =
      n_raw + static_cast<std::size_t>(std::count(visible.begin() + n_raw, visible.end(), 1));
  out.points.reserve(kept);
  out.intensity.reserve(kept);
  out.labels.reserve(kept);
  out.source.reserve(kept);
  appendVisible(crop.points_sensor, crop.labels, visible, n_raw, PointSource::map, out);
  appendVisible(object_points, object_labels, visible, n_raw + crop.points_sensor.size(),
                PointSource::object, out);
  return out;
}

}  // namespace unilips::densify
