#pragma once
// The tracked moving objects of the dense frames (§3.4: moving objects re-introduced at their
// pose at this time): each track's accumulated points in its box frame, and the objects alive
// at a frame, placed by their box pose then.
#include <Eigen/Geometry>
#include <cstdint>
#include <utility>
#include <vector>

#include "unilips/core/scan_source.hpp"
#include "unilips/outputs/boxes/tracker.hpp"
#include "unilips/outputs/densify/dense_frame.hpp"
#include "unilips/pipeline/scan_values.hpp"

namespace unilips::pipeline {

// One track's points in its box frame, in frame order: the points of frame runs[j].first start
// at runs[j].second (frames increasing, each run non-empty).
struct ObjectCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::pair<int, std::size_t>> runs;
};

// The cloud with one point per voxel_m cube of the box frame (core::firstInVoxel): the first
// in frame order. Each point keeps its frame; a run left empty is dropped.
ObjectCloud thinObjectCloud(const ObjectCloud& cloud, double voxel_m);

// Per track, the moving points of its measured frames inside its box (grown by margin_m), in
// the box frame; with voxel_m > 0 thinned by thinObjectCloud. scans: sensor frame; poses:
// T_world_lidar per scan; tracks: world frame.
std::vector<ObjectCloud> objectClouds(const core::ScanSource& scans,
                                      const std::vector<Eigen::Isometry3d>& poses,
                                      const ScanValues<uint8_t>& moving,
                                      const std::vector<boxes::Track>& tracks, double margin_m,
                                      double voxel_m);

// The tracked objects at frame i: each track with a state at frame i, placed by that state's
// box, with its points from the other frames (frame i's own are in the raw scan). The points
// are views into `clouds`, which must outlive the result.
std::vector<densify::PlacedObject> placedObjects(const std::vector<boxes::Track>& tracks,
                                                 const std::vector<ObjectCloud>& clouds,
                                                 const Eigen::Isometry3d& T_world_lidar, int i);

}  // namespace unilips::pipeline
