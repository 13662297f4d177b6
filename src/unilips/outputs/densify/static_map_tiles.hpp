#pragma once
// M_refined cut for the per-frame crop of the dense frames: square tiles on the world x-y plane
// (the points within a range of a pose are found by visiting the few tiles that meet the disc),
// each tile cut into small blocks with a bounding sphere and box, so that a block wholly hidden
// behind what is nearer in its spherical bins is skipped without looking at its points.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "unilips/outputs/densify/occlusion_culling.hpp"

namespace unilips::densify {

class RawScanBins;  // seen_through.hpp

// Map points cropped around one pose, in the sensor frame.
struct MapCrop {
  std::vector<Eigen::Vector3f> points_sensor;
  std::vector<uint16_t> labels;   // SemanticKITTI ids, one per point
  std::vector<uint32_t> indices;  // index of each point in the map as it was given
};

// A crop culled together with other points (visibleMask over occluders + crop): the map points
// kept, in the crop's order, and the occluders' mask.
struct CulledCrop {
  MapCrop map;
  std::vector<uint8_t> occluder_visible;  // one per occluder: 1 = visible
};

// The reference: visibleMask over the occluders followed by the crop, split back; with
// free_space, the visible map points it says were seen through are dropped as well (built with
// the same `culling`).
CulledCrop cullCrop(MapCrop crop, const std::vector<Eigen::Vector3f>& occluders_sensor,
                    const CullingConfig& culling, const RawScanBins* free_space = nullptr);

class StaticMapTiles {
 public:
  // labels: one per point, or empty (then every label is 0). tile_m: tile side, m; block_m:
  // block side inside a tile, m (5 m: the culled crop of a 1000-frame drive 11-13 % faster than
  // with 2 m blocks, the same points; BENCHMARK.md). Throws std::invalid_argument on a size
  // mismatch, tile_m or block_m <= 0 or more than 2^32 - 1 points.
  explicit StaticMapTiles(std::vector<Eigen::Vector3f> points_world,
                          std::vector<uint16_t> labels = {}, double tile_m = 25.0,
                          double block_m = 5.0);
  // The map of the points flagged in keep (one flag per point, nonzero = in the map; empty:
  // every point), without a copy of them: the same tiles, blocks and crops as the map of the
  // kept points alone, except that MapCrop::indices count in points_world. Throws as above, and
  // on a keep of another size.
  StaticMapTiles(const std::vector<Eigen::Vector3f>& points_world,
                 const std::vector<uint16_t>& labels, const std::vector<uint8_t>& keep,
                 double tile_m = 25.0, double block_m = 5.0);

  // The map points p with |p - t| <= max_range_m (3D Euclidean, t = the sensor position in the
  // world), in the sensor frame, ordered by tile, then block, then original index. The selection
  // is exactly that of a brute-force crop computing (p.cast<double>() - t).squaredNorm() <= R^2.
  MapCrop gather(const Eigen::Isometry3d& T_world_lidar, double max_range_m) const;

  // The crop culled together with the occluders (sensor frame, m; e.g. the raw scan and the
  // moving objects): exactly cullCrop(gather(T, R), occluders, culling), faster. Blocks are
  // visited nearest first, and a block whose nearest possible range fails the rule in every bin
  // it can reach (from its bounding sphere and box, detail::reachedBins), against the r_min of the
  // occluders and the blocks taken so far, is skipped without looking at its points: the rule would
  // cull all of them (the final r_min is at most the one seen then), and they cannot lower an
  // r_min. free_space as in cullCrop, tested from the bin and range the culling computed.
  CulledCrop gatherVisible(const Eigen::Isometry3d& T_world_lidar, double max_range_m,
                           const std::vector<Eigen::Vector3f>& occluders_sensor,
                           const CullingConfig& culling,
                           const RawScanBins* free_space = nullptr) const;
  // The same into `out` (previous contents replaced, capacity reused).
  void gatherVisible(const Eigen::Isometry3d& T_world_lidar, double max_range_m,
                     const std::vector<Eigen::Vector3f>& occluders_sensor,
                     const CullingConfig& culling, const RawScanBins* free_space,
                     CulledCrop& out) const;
  // The same, the visible map points (sensor frame, in the same order) appended to `points` and
  // their labels to `labels` unless it is null, the occluders' mask into `occluder_visible`
  // (replaced): for a caller that gathers them straight into its own buffer (the dense frame),
  // without a crop to copy from.
  void gatherVisible(const Eigen::Isometry3d& T_world_lidar, double max_range_m,
                     const std::vector<Eigen::Vector3f>& occluders_sensor,
                     const CullingConfig& culling, const RawScanBins* free_space,
                     std::vector<Eigen::Vector3f>& points, std::vector<uint16_t>* labels,
                     std::vector<uint8_t>& occluder_visible) const;

  std::size_t size() const { return x_.size(); }
  std::size_t tileCount() const { return tile_keys_.size(); }
  std::size_t blockCount() const { return blocks_.size(); }

 private:
  struct Block {
    uint32_t begin = 0;                  // points [begin, next block's begin)
    Eigen::Vector3f centre = {0, 0, 0};  // of the points' bounding box, world, m
    float radius_m = 0;                  // every point lies within this of the centre, m
    // Half sides of the points' bounding box (world axes), with a margin for rounding, m: a flat
    // block (road, roof) spans far fewer elevation bins than its sphere.
    Eigen::Vector3f half_extent_m = {0, 0, 0};
  };
  // Indices of the tiles meeting the disc of radius r around t on the x-y plane.
  std::vector<std::size_t> tilesInRange(const Eigen::Vector3d& t, double r) const;
  // First sorted point of block b (b = blockCount(): one past the last point).
  uint32_t blockBegin(std::size_t b) const {
    return b < blocks_.size() ? blocks_[b].begin : static_cast<uint32_t>(x_.size());
  }
  Eigen::Vector3f point(std::size_t k) const { return {x_[k], y_[k], z_[k]}; }
  uint32_t blockEnd(std::size_t b) const { return blockBegin(b + 1); }
  // gatherVisible's body: visible map points appended to points, and to labels and indices
  // unless null.
  void appendVisible(const Eigen::Isometry3d& T_world_lidar, double max_range_m,
                     const std::vector<Eigen::Vector3f>& occluders_sensor,
                     const CullingConfig& culling, const RawScanBins* free_space,
                     std::vector<Eigen::Vector3f>& points, std::vector<uint16_t>* labels,
                     std::vector<uint32_t>* indices, std::vector<uint8_t>& occluder_visible) const;

  double tile_m_;
  // The points by axis (the gather's loops read them a chunk at a time), sorted by tile, block,
  // original index; labels and original indices sorted alike.
  std::vector<float> x_, y_, z_;
  std::vector<uint16_t> labels_;
  std::vector<uint32_t> original_;
  std::vector<int64_t> tile_keys_;    // sorted keys of the non-empty tiles
  std::vector<uint32_t> tile_block_;  // tile k holds blocks [tile_block_[k], tile_block_[k+1])
  std::vector<Block> blocks_;
};

}  // namespace unilips::densify
