#pragma once
// The dense-depth branch over a sequence (§3.4 "Dense depth"): for every frame, the static
// points of M_refined around the pose go into the sensor frame with T'; moving objects are
// re-introduced for that time (the scan's own moving points, and every tracked object's
// accumulated points moved by its box pose at that time); adaptive spherical occlusion culling
// keeps what the sensor could see. Writes dense scans and a depth map per camera.
//
// With ground-truth depth images, the dense depth maps and the raw scan's depth maps are scored
// in the range bins 0-80 / 80-150 / 150-250 m; density is the dense frame's points over the raw
// scan's per range bin.
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "unilips/core/scan_source.hpp"
#include "unilips/eval/depth.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/outputs/boxes/tracker.hpp"
#include "unilips/outputs/densify/dense_frame.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/pipeline/scan_values.hpp"

namespace unilips::pipeline {

struct DensifyStageConfig {
  bool enabled = true;
  bool write_scans = true;      // dense/velodyne/<frame>.bin (the largest output by far)
  bool tracked_objects = true;  // re-introduce tracked objects' accumulated points
  densify::DenseFrameConfig frame;
  // Ours: depth maps cull the dense points again about each camera centre (false: z-buffer of
  // the LiDAR-culled points, then the image-space rules below; measured better with them).
  bool cull_per_camera = false;
  // Ours: and in image space over a sliding window of this half size (px, 0 = off), see
  // densify::cullDepthImage.
  int depth_window_half_px = 2;
  // Ours: and clears the pixels within this many of a much farther one (the foreground's border,
  // see densify::cullDepthImage; 0 = off).
  int depth_edge_half_px = 2;
  // Depth maps (dense and raw) at the camera's exposure time: the frame is moved by the ego
  // motion between the scan's reference time and the image's timestamp (refined poses,
  // interpolated), as the lifting does; false: projected as of the scan's time.
  bool compensate_ego_motion = true;
  // A tracked object collects the scan's moving points inside its box grown by this, m.
  double object_margin_m = 0.2;
  // Ours: a tracked object's accumulated points keep one per cube of this side in its box frame
  // (the first in frame order), m; 0 = every point of every frame. A track seen for hundreds of
  // frames would otherwise bring hundreds of copies of its surface into every dense frame.
  double object_voxel_m = 0.03;
  std::vector<double> bin_edges_m = {0, 80, 150, 250};  // metrics range bins, m
};

struct DensifyStageResult {
  bool ran = false;
  std::size_t dense_points = 0, raw_points = 0;  // over all frames
  bool has_depth_scores = false;
  std::vector<eval::DepthBinMetrics> dense_depth, raw_depth;  // per bin, per-image means
  std::vector<double> density_ratio;                          // per bin, pooled over frames
  double density_ratio_all = 0;                               // points within the last edge
  double densify_s = 0;                                       // wall time, writing included
};

// scans: deskewed, sensor frame; poses: refined T'; map_points / map_labels / in_refined: M with
// its labels and the IWU's keep flag (the points are taken by value and freed once tiled: a
// caller done with them moves them in); labels / moving: the fusion stage's per-point outputs;
// tracks: the boxes stage's (world frame; may be empty). Files go under out (dense/...).
DensifyStageResult runDensify(const io::Sequence& seq, const core::ScanSource& scans,
                              const std::vector<Eigen::Isometry3d>& poses,
                              std::vector<Eigen::Vector3f> map_points,
                              const std::vector<uint16_t>& map_labels,
                              const std::vector<uint8_t>& in_refined,
                              const ScanValues<uint16_t>& labels, const ScanValues<uint8_t>& moving,
                              const std::vector<boxes::Track>& tracks,
                              const DensifyStageConfig& config, const std::filesystem::path& out,
                              const Progress& progress = {});

}  // namespace unilips::pipeline
