#pragma once
// Per-frame boxes of moving objects (§3.4 "3D Bounding Boxes"): the moving points of three
// consecutive scans, aligned with the refined poses T', are clustered with HDBSCAN and each
// cluster gets a minimum enclosing cuboid with a class-dependent minimum size. The tracker
// (tracker.hpp) associates the boxes over time and estimates their velocities.
//
// Steps: the window's moving points go into the centre scan's LiDAR frame (T_centre^-1 T_k);
// they are downsampled to one point per voxel of voxel_m (the first in window order), the voxel
// points are clustered, and every window point takes the cluster of its voxel. Per cluster:
//  - class: the most frequent static class (core::toStatic) among its points' movable labels,
//    bicycle and motorcycle counted as bicyclist and motorcyclist (a moving one is ridden), ties
//    to the smaller id; when none is movable (ours: e.g. out of every camera's view), by the
//    fitted size: longer than 6 m or taller than 2.6 m truck, at most 1.2 x 1.0 m and at least
//    1 m tall person, at most 2.3 x 1.0 m bicyclist, otherwise car;
//  - clusters whose labelled points are mostly of non-movable classes are dropped (ours,
//    drop_static_clusters; unlabelled points do not vote);
//  - cuboid: objects move between scans (a car at 15 m/s is smeared by about 3 m over a 3-scan
//    window at 10 Hz), so with fit_on_current_scan the box is fitted to the cluster's points of
//    the centre scan when there are at least min_points of them, otherwise to all its points;
//  - the class's minimum size (minimumSizeFor), grown away from the sensor (the origin);
//  - score = n / (n + score_half_points), n the cluster's points in the whole window: 0.5 at
//    score_half_points, approaching 1 for well-observed objects;
//  - num_points = the cluster's points in the centre scan; moving = true; track_id = -1;
//    velocity zero (the tracker fills it).
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "unilips/core/box.hpp"
#include "unilips/outputs/boxes/cuboid.hpp"
#include "unilips/outputs/boxes/hdbscan.hpp"

namespace unilips::boxes {

struct MovingScan {                            // one scan's moving points (its MOS mask)
  std::vector<Eigen::Vector3f> points_sensor;  // LiDAR frame of that scan, m
  std::vector<uint16_t> labels;                // SemanticKITTI ids per point (moving-* or static)
  Eigen::Isometry3d T_world_lidar = Eigen::Isometry3d::Identity();  // refined pose of that scan
};

// The HDBSCAN defaults of the boxes stage: every object may be its own cluster, even when it is
// the only mover in the window (allow_single_cluster), so a cluster does not depend on whether
// other, far-away objects are present.
inline HdbscanConfig detectionHdbscanDefaults() {
  HdbscanConfig c;
  c.allow_single_cluster = true;
  return c;
}

struct DetectConfig {
  int window_scans = 3;  // scans aggregated around the centre (the paper's 3), odd, >= 1
  // Voxel of the downsampling before clustering (m, > 0). Ours: 0.3 m, below the gaps between
  // objects and the width of a person. HDBSCAN's cost grows with the points times their
  // neighbours within max_edge_m, i.e. as voxel_m^-4 on surfaces: on a busy window (21k points:
  // 8 cars, 6 people, 3 scans) detectBoxes takes about 12 ms at 0.3 m, 20 ms at 0.25 m and
  // 90 ms at 0.15 m on one core. The cuboid is fitted to the full-resolution points.
  double voxel_m = 0.3;
  HdbscanConfig hdbscan = detectionHdbscanDefaults();
  CuboidConfig cuboid;
  // Fewest centre-scan points of a cluster for the box to be fitted to them alone (points).
  int min_points = 10;
  bool fit_on_current_scan = true;  // false: fit to all the cluster's window points
  double score_half_points = 50;    // window points at which the score is 0.5 (points, > 0)
  // Ours: a cluster most of whose labelled points carry a class that does not move (road,
  // building, vegetation...) is a false moving candidate and makes no box.
  bool drop_static_clusters = true;
  // Ours: beyond far_range_m (bird's-eye range of the cluster's centroid, m; 0 = off) clusters
  // come from a second HDBSCAN pass with smaller clusters: an object there returns a few dozen
  // points, below min_cluster_size after the voxel downsampling.
  double far_range_m = 100;
  int far_min_cluster_size = 5;
  int far_min_samples = 3;
};

// Boxes at scan `centre` of `scans` (the window is the scans within window_scans / 2 of it,
// clipped at the ends of the sequence), in that scan's LiDAR frame. Throws
// std::invalid_argument when centre is out of range, a scan's labels and points differ in
// number, or the config is out of range.
std::vector<core::Box3> detectBoxes(const std::vector<MovingScan>& scans, std::size_t centre,
                                    const DetectConfig& config = {});

}  // namespace unilips::boxes
