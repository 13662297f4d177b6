#pragma once
// f_mos: initial moving-object segmentation from free-space evidence (§3.1, "Motion Cues").
// No learned weights: a point of scan t is moving when neighbouring scans k, registered by the
// odometry poses, saw through the place where the point is now (the ray of scan k in that
// direction returned from clearly beyond it, so that place was free at time k). Evidence is
// counted over the window of neighbours, ground points are never moving, and the flags are
// cleaned up per connected cluster of points.
//
// Scans are deskewed (every point in the sensor frame at the scan's reference time) and in
// their own sensor frame; T_world_scan[k] is the pose of that frame. Heights are measured along
// the world z axis, so the world frame must be roughly gravity-aligned (odometry frames anchored
// at a level first scan are).
//
// What it can and cannot see. A car ahead in the ego's lane at the ego's speed looks static in
// the sensor frame, but it vacates road that later scans see through, so it is found (see
// tests/dynamics/test_range_image.cpp). Blind: objects that move less than the free-space
// margin over the window (slow pedestrians far away), surfaces that slide along themselves
// (the long side of a parallel car) unless the cluster clean-up joins them to a moving end, and
// object parts within mover_clearance_m of the ground (tyre contact, soles), never moving.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "unilips/core/point_cloud.hpp"
#include "unilips/dynamics/range_image.hpp"

namespace unilips::dynamics {

struct MosConfig {
  int window = 5;                        // neighbouring scans before and after the query scan
  float range_image_res_deg = 0.4f;      // neighbour range-image pixel size (azimuth, elevation)
  int range_image_neighbourhood_px = 1;  // a neighbour's range at a pixel = min over +-px
  // A point at range r (in scan k's frame) lies in scan k's free space when k's range at its
  // pixel exceeds r by free_space_margin_m + free_space_margin_per_m * r.
  float free_space_margin_m = 0.2f;
  float free_space_margin_per_m = 0.005f;
  float min_range_m = 2.0f;   // points nearer to their sensor are not tested (ego body), m
  float max_range_m = 80.0f;  // nor points farther (sparse, pose errors grow), m
  int min_conflicts = 2;      // neighbours whose free space holds the point -> moving seed
  // Ground: cells of ground_cell_m on the world-z-aligned plane; the ground height of a cell is
  // the lowest point within +-1 cell; points up to ground_height_m above it are never moving.
  float ground_cell_m = 1.0f;
  float ground_height_m = 0.25f;
  // Clean-up: points (non-ground) are linked into clusters through voxels of cluster_radius_m
  // touching each other; a cluster is moving when it holds at least min_cluster_seeds seeds
  // and a share of at least cluster_moving_ratio of its points are seeds; all its points then
  // are moving, and seeds in other clusters are dropped.
  float cluster_radius_m = 0.3f;
  int min_cluster_seeds = 3;
  float cluster_moving_ratio = 0.25f;
  // Movers touch the ground: points of the ground band more than mover_clearance_m above the
  // ground height (wheels, feet, not the road under them) join a mover when a moving point lies
  // within cluster_radius_m. A negative value disables this.
  float mover_clearance_m = 0.06f;
};

// Per-point moving flags (1 = moving) of scans[index], using scans index-window..index+window.
// scans and T_world_scan have the same length; throws std::invalid_argument otherwise.
std::vector<uint8_t> segmentMoving(const std::vector<const core::PointCloud*>& scans,
                                   const std::vector<Eigen::Isometry3d>& T_world_scan,
                                   std::size_t index, const MosConfig& config = {});

// The same for every scan of a sequence; builds each range image once (sliding window).
std::vector<std::vector<uint8_t>> segmentMovingSequence(
    const std::vector<const core::PointCloud*>& scans,
    const std::vector<Eigen::Isometry3d>& T_world_scan, const MosConfig& config = {});

// A neighbour: its range image and pose.
struct MosNeighbour {
  const RangeImage* image = nullptr;
  Eigen::Isometry3d T_world_scan = Eigen::Isometry3d::Identity();
};

// The core step, for callers that keep range images: flags of `scan` (pose T_world_scan)
// against the given neighbours.
std::vector<uint8_t> segmentMoving(const core::PointCloud& scan,
                                   const Eigen::Isometry3d& T_world_scan,
                                   const std::vector<MosNeighbour>& neighbours,
                                   const MosConfig& config = {});

// Range-image settings of a MosConfig.
RangeImageConfig rangeImageConfig(const MosConfig& config);

// Per-point ground flags (1 = ground) as segmentMoving uses them.
std::vector<uint8_t> groundMask(const core::PointCloud& scan, const Eigen::Matrix3d& R_world_scan,
                                const MosConfig& config = {},
                                std::vector<float>* above_ground = nullptr);

}  // namespace unilips::dynamics
