// StaticMapTiles::gatherVisible: the culled crop of the dense frame, skipping the blocks of the
// map that the occlusion culling would remove whole (static_map_tiles.hpp). On a long drive the
// 250 m disc holds millions of map points, most of them behind the facades and cars nearest to
// the sensor; visiting the blocks nearest first lets the near surfaces hide the far blocks
// before their points are touched.
#include <algorithm>
#include <cmath>
#include <limits>

#include "unilips/outputs/densify/seen_through.hpp"
#include "unilips/outputs/densify/spherical_bins.hpp"
#include "unilips/outputs/densify/static_map_tiles.hpp"

namespace unilips::densify {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr uint32_t kNoBin = std::numeric_limits<uint32_t>::max();
// A block is tested against the bins only when its bounding sphere covers at most this many
// (nearby blocks cover thousands and are seldom hidden).
constexpr long kMaxTestedBins = 4096;

// The r_min grid of the culling, filled as points are added (one per calling thread, reused:
// 1.6 M bins at the default 0.2 deg), and each added point's bin and range.
class RangeGrid {
 public:
  RangeGrid(const detail::BinGrid& grid, const CullingConfig& c)
      : grid_(grid), min_range_(static_cast<float>(c.min_range_m)) {
    thread_local std::vector<float> kept;
    r_min_ = &kept;
    r_min_->assign(grid.size(), kInf);
  }
  // Adds sensor-frame points q[0, n) exactly as visibleMask bins them (their bins found four at
  // a time, BinGrid::binsOf); each one's bin (kNoBin: it takes no part) and range are appended
  // to `bin` and `range`.
  void addAll(const Eigen::Vector3f* q, std::size_t n, std::vector<uint32_t>& bin,
              std::vector<float>& range) {
    const std::size_t first = bin.size();
    bin.resize(first + n);
    range.resize(first + n);
    grid_.binsOf(q, n, bin.data() + first);
    for (std::size_t k = 0; k < n; ++k) {
      const float r = q[k].norm();
      range[first + k] = r;
      if (!(std::isfinite(r) && r >= min_range_)) {
        bin[first + k] = kNoBin;
        continue;
      }
      float& slot = (*r_min_)[bin[first + k]];
      slot = std::min(slot, r);
    }
  }
  float rMin(uint32_t bin) const { return (*r_min_)[bin]; }
  // Whether every bin a sphere (centre c, sensor frame, radius rho) can reach holds a range
  // below `limit`, m. False when the sphere is too near to be tested.
  bool allBelow(const Eigen::Vector3d& c, double rho, double limit) const {
    const double h = std::hypot(c.x(), c.y()), d = c.norm();
    if (!(h > 1.01 * rho) || !(d > 2.0 * rho)) return false;
    const double daz = std::asin(rho / h), del = std::asin(rho / d);
    const double az = std::atan2(c.y(), c.x()) + detail::kPiD,
                 el = std::atan2(c.z(), h) + 0.5 * detail::kPiD;
    // One bin of margin on every side covers the approximate atan2 and float rounding.
    const long col_lo = static_cast<long>(std::floor((az - daz) * grid_.cols_per_rad)) - 1;
    const long col_hi = static_cast<long>(std::floor((az + daz) * grid_.cols_per_rad)) + 1;
    const long row_lo =
        std::max(0L, static_cast<long>(std::floor((el - del) * grid_.rows_per_rad)) - 1);
    const long row_hi =
        std::min(static_cast<long>(grid_.rows) - 1,
                 static_cast<long>(std::floor((el + del) * grid_.rows_per_rad)) + 1);
    const long cols = grid_.cols;
    if (col_hi - col_lo + 1 >= cols ||
        (col_hi - col_lo + 1) * (row_hi - row_lo + 1) > kMaxTestedBins)
      return false;
    const float bound = static_cast<float>(limit);
    for (long row = row_lo; row <= row_hi; ++row) {
      const float* line = r_min_->data() + row * cols;
      for (long col = col_lo; col <= col_hi; ++col)
        if (!(line[(col % cols + cols) % cols] < bound)) return false;
    }
    return true;
  }

 private:
  const detail::BinGrid& grid_;
  float min_range_;
  std::vector<float>* r_min_;
};

}  // namespace

CulledCrop StaticMapTiles::gatherVisible(const Eigen::Isometry3d& T_world_lidar, double max_range_m,
                                         const std::vector<Eigen::Vector3f>& occluders_sensor,
                                         const CullingConfig& culling,
                                         const RawScanBins* free_space) const {
  CulledCrop out;
  gatherVisible(T_world_lidar, max_range_m, occluders_sensor, culling, free_space, out);
  return out;
}

void StaticMapTiles::gatherVisible(const Eigen::Isometry3d& T_world_lidar, double max_range_m,
                                   const std::vector<Eigen::Vector3f>& occluders_sensor,
                                   const CullingConfig& culling, const RawScanBins* free_space,
                                   CulledCrop& out) const {
  const double alpha = culling.rule == CullingRule::adaptive ? culling.alpha : 0.0;
  if (culling.rule == CullingRule::none || !(alpha < 1.0)) {
    out = cullCrop(gather(T_world_lidar, max_range_m), occluders_sensor, culling, free_space);
    return;
  }
  visibleMask({}, culling);  // the same configuration errors as the culling itself
  out.map.points_sensor.clear(), out.map.labels.clear(), out.map.indices.clear();
  const detail::BinGrid grid(culling);
  RangeGrid r_min(grid, culling);
  // Per point taken (occluders first): its bin, range and, for map points, sorted index (the
  // sensor-frame point is computed again for the visible ones: 12 bytes less per point, tens of
  // MB per thread on a long drive), and one block's sensor-frame points. Kept by the calling
  // thread across calls; nothing below waits on TBB, so no other call can run on this thread in
  // the meantime and share them.
  thread_local std::vector<uint32_t> bin, taken_index;
  thread_local std::vector<float> range;
  thread_local std::vector<Eigen::Vector3f> block_points;
  bin.clear(), range.clear(), taken_index.clear();
  r_min.addAll(occluders_sensor.data(), occluders_sensor.size(), bin, range);
  const double base = cullingTolerance(culling, 0.0);

  // The blocks that may hold points within range, nearest possible range first.
  const Eigen::Vector3d t = T_world_lidar.translation();
  const Eigen::Matrix3d R_lidar_world = T_world_lidar.rotation().transpose();
  const double r2 = max_range_m * max_range_m;
  struct Candidate {
    double nearest_m;
    uint32_t block;
    Eigen::Vector3d centre_sensor;
  };
  thread_local std::vector<Candidate> order;  // kept like the per-point arrays above
  order.clear();
  if (max_range_m >= 0.0)
    for (std::size_t tile : tilesInRange(t, max_range_m))
      for (uint32_t b = tile_block_[tile]; b < tile_block_[tile + 1]; ++b) {
        const Eigen::Vector3d c = R_lidar_world * (blocks_[b].centre.cast<double>() - t);
        const double nearest = c.norm() - blocks_[b].radius_m;
        if (nearest <= max_range_m) order.push_back({nearest, b, c});
      }
  std::sort(order.begin(), order.end(), [](const Candidate& a, const Candidate& b) {
    return a.nearest_m < b.nearest_m || (a.nearest_m == b.nearest_m && a.block < b.block);
  });

  // Nearest first: a block hidden in every bin it can reach (with a margin for rounding) is
  // culled whole by the rule -- its points lie farther than r_min + T(r) everywhere, and the
  // final r_min is at most the one seen here -- and cannot lower an r_min: it is skipped.
  // The sensor-frame point of sorted map point k, as gather() computes it.
  const auto toSensor = [&](uint32_t k) {
    return (R_lidar_world * (points_[k].cast<double>() - t)).cast<float>().eval();
  };
  thread_local std::vector<std::pair<uint32_t, uint32_t>> kept;  // (block, first point taken)
  kept.clear();
  for (const Candidate& c : order) {
    const Block& block = blocks_[c.block];
    const double nearest = std::max(0.0, c.nearest_m);
    const double limit = (1.0 - alpha) * nearest - base - 1e-3 * (1.0 + nearest);
    if (limit > 0 && r_min.allBelow(c.centre_sensor, block.radius_m, limit)) continue;
    kept.emplace_back(c.block, static_cast<uint32_t>(taken_index.size()));
    // A block within range whole (1 mm to spare) needs no test per point.
    const bool whole = c.centre_sensor.norm() + block.radius_m <= max_range_m - 1e-3;
    block_points.clear();
    for (uint32_t k = block.begin; k < blockEnd(c.block); ++k) {
      const Eigen::Vector3d d = points_[k].cast<double>() - t;
      if (!whole && !(d.squaredNorm() <= r2)) continue;
      taken_index.push_back(k);
      block_points.push_back(toSensor(k));
    }
    r_min.addAll(block_points.data(), block_points.size(), bin, range);
  }

  // The rule with the final r_min, exactly as visibleMask evaluates it.
  const auto a = static_cast<float>(alpha), b = static_cast<float>(base);
  const auto visible = [&](std::size_t j) {
    return bin[j] != kNoBin && range[j] <= r_min.rMin(bin[j]) + b + a * range[j];
  };
  const std::size_t n_occluders = occluders_sensor.size();
  out.occluder_visible.resize(n_occluders);
  for (std::size_t j = 0; j < n_occluders; ++j) out.occluder_visible[j] = visible(j) ? 1 : 0;
  // The visible map points in the order of gather(): by block (stored in tile order).
  std::sort(kept.begin(), kept.end());
  for (const auto& [block, first] : kept) {
    for (uint32_t o = first; o < taken_index.size() && taken_index[o] >= blocks_[block].begin &&
                             taken_index[o] < blockEnd(block);
         ++o) {
      const std::size_t j = n_occluders + o;
      if (!visible(j) || (free_space && free_space->seenThroughInBin(bin[j], range[j]))) continue;
      out.map.points_sensor.push_back(toSensor(taken_index[o]));
      out.map.labels.push_back(labels_[taken_index[o]]);
      out.map.indices.push_back(original_[taken_index[o]]);
    }
  }
}

CulledCrop cullCrop(MapCrop crop, const std::vector<Eigen::Vector3f>& occluders_sensor,
                    const CullingConfig& culling, const RawScanBins* free_space) {
  std::vector<Eigen::Vector3f> all;
  all.reserve(occluders_sensor.size() + crop.points_sensor.size());
  all.insert(all.end(), occluders_sensor.begin(), occluders_sensor.end());
  all.insert(all.end(), crop.points_sensor.begin(), crop.points_sensor.end());
  const std::vector<uint8_t> mask = visibleMask(all, culling);
  CulledCrop out;
  const std::size_t n = occluders_sensor.size();
  out.occluder_visible.assign(mask.begin(), mask.begin() + static_cast<std::ptrdiff_t>(n));
  for (std::size_t k = 0; k < crop.points_sensor.size(); ++k) {
    if (!mask[n + k] || (free_space && free_space->seenThrough(crop.points_sensor[k]))) continue;
    out.map.points_sensor.push_back(crop.points_sensor[k]);
    out.map.labels.push_back(crop.labels[k]);
    out.map.indices.push_back(crop.indices[k]);
  }
  return out;
}

}  // namespace unilips::densify
