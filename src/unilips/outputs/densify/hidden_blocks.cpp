// StaticMapTiles::gatherVisible: the culled crop of the dense frame, skipping the blocks of the
// map that the occlusion culling would remove whole (static_map_tiles.hpp). On a long drive the
// 250 m disc holds millions of map points, most of them behind the facades and cars nearest to
// the sensor; visiting the blocks nearest first lets the near surfaces hide the far blocks
// before their points are touched.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "unilips/outputs/densify/block_bins.hpp"
#include "unilips/outputs/densify/seen_through.hpp"
#include "unilips/outputs/densify/sensor_lanes.hpp"
#include "unilips/outputs/densify/spherical_bins.hpp"
#include "unilips/outputs/densify/static_map_tiles.hpp"

namespace unilips::densify {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr uint32_t kNoBin = std::numeric_limits<uint32_t>::max();
// A block is tested against the bins only when it can reach at most this many (nearby blocks
// reach thousands and are seldom hidden).
constexpr long kMaxTestedBins = 4096;

// The r_min grid of the culling, filled as points are added, and each added point's bin. Beside
// each bin's r_min lies the nearest raw return of the free-space bin holding it (+inf without
// the free-space test, RawScanBins::writeNearest): the last pass reads both from one cache line.
// One table per calling thread, reused (1.6 M bins at the default 0.2 deg); only the bins the
// last call wrote are set back to +inf.
class RangeGrid {
 public:
  RangeGrid(const detail::BinGrid& grid, const CullingConfig& c, const RawScanBins* free_space)
      : grid_(grid), min_range_(static_cast<float>(c.min_range_m)) {
    thread_local Table table;
    t_ = &table;
    if (table.values.size() != 2 * grid.size()) {
      table.values.assign(2 * grid.size(), kInf);
    } else if (table.lo < table.hi) {
      std::fill(table.values.begin() + static_cast<std::ptrdiff_t>(2 * table.lo),
                table.values.begin() + static_cast<std::ptrdiff_t>(2 * table.hi), kInf);
    }
    table.lo = grid.size(), table.hi = 0;
    if (free_space) {
      const auto [first, end] = free_space->writeNearest(table.values.data() + 1, 2);
      if (first < end) table.lo = first, table.hi = end;
    }
  }
  // Adds sensor-frame points q[0, n) exactly as visibleMask bins them (their bins found four at
  // a time, BinGrid::binsOf); each one's bin is appended to `bin` (kNoBin: it takes no part).
  // Its range is not kept: q.norm() gives it again, to the bit.
  void addAll(const Eigen::Vector3f* q, std::size_t n, std::vector<uint32_t>& bin) {
    const std::size_t first = bin.size();
    bin.resize(first + n);
    grid_.binsOf(q, n, bin.data() + first);
    for (std::size_t k = 0; k < n; ++k) update(q[k].norm(), bin[first + k]);
  }
  // The same for points given by axis with their ranges (detail::toSensor's output).
  void addAll(const float* x, const float* y, const float* z, const float* range_m, std::size_t n,
              std::vector<uint32_t>& bin) {
    const std::size_t first = bin.size();
    bin.resize(first + n);
    grid_.binsOf(x, y, z, n, bin.data() + first);
    for (std::size_t k = 0; k < n; ++k) update(range_m[k], bin[first + k]);
  }
  float rMin(uint32_t bin) const { return t_->values[2 * std::size_t{bin}]; }
  // Per bin b: [2 b] its r_min, [2 b + 1] the nearest raw return of its free-space bin, m.
  const float* values() const { return t_->values.data(); }
  // Whether every bin of `span` (detail::reachedBins) holds a range below `limit`, m. False
  // for an empty span.
  bool allBelow(const detail::BinSpan& span, double limit) const {
    if (span.empty() || span.bins() > kMaxTestedBins) return false;
    const long cols = grid_.cols;
    const float bound = static_cast<float>(limit);
    // The columns wrap in azimuth: [first, cols) then [0, rest) (fewer than cols in all).
    const long first = (span.col_lo % cols + cols) % cols, width = span.col_hi - span.col_lo + 1;
    const long head = std::min(width, cols - first), rest = width - head;
    for (long row = span.row_lo; row <= span.row_hi; ++row) {
      const float* line = t_->values.data() + 2 * row * cols;
      for (long col = first; col < first + head; ++col)
        if (!(line[2 * col] < bound)) return false;
      for (long col = 0; col < rest; ++col)
        if (!(line[2 * col] < bound)) return false;
    }
    return true;
  }

 private:
  struct Table {
    std::vector<float> values;
    std::size_t lo = 0, hi = 0;  // bins [lo, hi) may hold values other than +inf
  };
  void update(float r, uint32_t& bin) {
    if (!(std::isfinite(r) && r >= min_range_)) {
      bin = kNoBin;
      return;
    }
    float& slot = t_->values[2 * std::size_t{bin}];
    slot = std::min(slot, r);
    t_->lo = std::min<std::size_t>(t_->lo, bin), t_->hi = std::max<std::size_t>(t_->hi, bin + 1);
  }

  const detail::BinGrid& grid_;
  float min_range_;
  Table* t_;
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
  out.map.points_sensor.clear(), out.map.labels.clear(), out.map.indices.clear();
  appendVisible(T_world_lidar, max_range_m, occluders_sensor, culling, free_space,
                out.map.points_sensor, &out.map.labels, &out.map.indices, out.occluder_visible);
}

void StaticMapTiles::gatherVisible(const Eigen::Isometry3d& T_world_lidar, double max_range_m,
                                   const std::vector<Eigen::Vector3f>& occluders_sensor,
                                   const CullingConfig& culling, const RawScanBins* free_space,
                                   std::vector<Eigen::Vector3f>& points,
                                   std::vector<uint16_t>* labels,
                                   std::vector<uint8_t>& occluder_visible) const {
  appendVisible(T_world_lidar, max_range_m, occluders_sensor, culling, free_space, points, labels,
                nullptr, occluder_visible);
}

void StaticMapTiles::appendVisible(const Eigen::Isometry3d& T_world_lidar, double max_range_m,
                                   const std::vector<Eigen::Vector3f>& occluders_sensor,
                                   const CullingConfig& culling, const RawScanBins* free_space,
                                   std::vector<Eigen::Vector3f>& points,
                                   std::vector<uint16_t>* labels, std::vector<uint32_t>* indices,
                                   std::vector<uint8_t>& occluder_visible) const {
  const double alpha = culling.rule == CullingRule::adaptive ? culling.alpha : 0.0;
  if (culling.rule == CullingRule::none || !(alpha < 1.0)) {
    CulledCrop c =
        cullCrop(gather(T_world_lidar, max_range_m), occluders_sensor, culling, free_space);
    points.insert(points.end(), c.map.points_sensor.begin(), c.map.points_sensor.end());
    if (labels) labels->insert(labels->end(), c.map.labels.begin(), c.map.labels.end());
    if (indices) indices->insert(indices->end(), c.map.indices.begin(), c.map.indices.end());
    occluder_visible = std::move(c.occluder_visible);
    return;
  }
  visibleMask({}, culling);  // the same configuration errors as the culling itself
  const detail::BinGrid grid(culling);
  RangeGrid r_min(grid, culling, free_space);
  // Per point taken (occluders first) its bin. Kept by the calling thread across calls; nothing
  // below waits on TBB, so no other call can run on this thread in the meantime and share it.
  // Only the bin is kept per point (4 bytes; millions of points on a long drive): the last pass
  // walks the kept blocks again and recomputes each taken point's sensor-frame point and range,
  // bit for bit as the first pass did.
  thread_local std::vector<uint32_t> bin;
  bin.clear();
  r_min.addAll(occluders_sensor.data(), occluders_sensor.size(), bin);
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
  // A block's points go to the sensor frame as gather() computes them (detail::toSensor), a
  // chunk at a time; a block within range whole (1 mm to spare) needs no test per point.
  const Eigen::Matrix3d R_world_lidar = T_world_lidar.rotation();
  const detail::SensorFrame frame(T_world_lidar);
  alignas(32) float qx[detail::kSensorChunk], qy[detail::kSensorChunk], qz[detail::kSensorChunk],
      range[detail::kSensorChunk];
  alignas(32) uint32_t offset[detail::kSensorChunk];
  // Per chunk of the block from point k0: f(k0, m), the m points taken in qx .. offset [0, m).
  const auto forTaken = [&](uint32_t block, bool whole, const auto& f) {
    const uint32_t end = blockEnd(block);
    for (uint32_t k0 = blocks_[block].begin; k0 < end; k0 += detail::kSensorChunk) {
      const std::size_t m = detail::toSensor(frame, x_.data() + k0, y_.data() + k0, z_.data() + k0,
                                             std::min<std::size_t>(detail::kSensorChunk, end - k0),
                                             r2, whole, qx, qy, qz, range, offset);
      f(k0, m);
    }
  };
  struct Kept {
    uint32_t block, first;  // first: the bin of its first point taken (after the occluders')
    bool whole;
    bool operator<(const Kept& o) const { return block < o.block; }
  };
  thread_local std::vector<Kept> kept;
  kept.clear();
  for (const Candidate& c : order) {
    const Block& block = blocks_[c.block];
    const double nearest = std::max(0.0, c.nearest_m);
    const double limit = (1.0 - alpha) * nearest - base - 1e-3 * (1.0 + nearest);
    if (limit > 0 &&
        r_min.allBelow(detail::reachedBins(
                           grid, c.centre_sensor,
                           detail::boxReach(c.centre_sensor, block.radius_m,
                                            block.half_extent_m.cast<double>(), R_world_lidar)),
                       limit))
      continue;
    const bool whole = c.centre_sensor.norm() + block.radius_m <= max_range_m - 1e-3;
    kept.push_back({c.block, static_cast<uint32_t>(bin.size()), whole});
    forTaken(c.block, whole,
             [&](uint32_t, std::size_t m) { r_min.addAll(qx, qy, qz, range, m, bin); });
  }

  // The rule with the final r_min, exactly as visibleMask evaluates it.
  const auto a = static_cast<float>(alpha), b = static_cast<float>(base);
  const auto visible = [&](uint32_t bn, float range) {
    return bn != kNoBin && range <= r_min.rMin(bn) + b + a * range;
  };
  const std::size_t n_occluders = occluders_sensor.size();
  occluder_visible.resize(n_occluders);
  for (std::size_t j = 0; j < n_occluders; ++j)
    occluder_visible[j] = visible(bin[j], occluders_sensor[j].norm()) ? 1 : 0;
  // The visible map points in the order of gather(): by block (stored in tile order), the
  // blocks' points taken again as in the first pass.
  // The free-space test from the nearest return stored beside the bin's r_min.
  std::sort(kept.begin(), kept.end());
  const float* values = r_min.values();
  for (const Kept& kb : kept) {
    uint32_t j = kb.first;
    forTaken(kb.block, kb.whole, [&](uint32_t k0, std::size_t m) {
      for (std::size_t i = 0; i < m; ++i) {
        const uint32_t bn = bin[j++];
        const float r = range[i];
        if (bn == kNoBin) continue;
        const float* v = values + 2 * std::size_t{bn};
        if (!(r <= v[0] + b + a * r) || (free_space && free_space->seenThroughAt(v[1], r)))
          continue;
        const uint32_t k = k0 + offset[i];
        points.emplace_back(qx[i], qy[i], qz[i]);
        if (labels) labels->push_back(labels_[k]);
        if (indices) indices->push_back(original_[k]);
      }
    });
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
