#pragma once
// f_map over a sequence: refined poses T' and the static map M from the deskewed scans and the
// f_mos flags, and the DynamicMap figures of M when the log has per-point labels.
#include <Eigen/Geometry>
#include <vector>

#include "unilips/eval/dynamic_map.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/mapping/free_space.hpp"
#include "unilips/mapping/mapping.hpp"
#include "unilips/mapping/static_map.hpp"

namespace unilips::pipeline {

struct MappingStageConfig {
  mapping::MappingConfig mapping;
  bool use_imu = true;  // IMU preintegration residuals in the pose graph when the log has an IMU
  double map_voxel_m = 0.1;  // static map resolution, finer than the 0.2 m propagation radius
  bool free_space_cleaning = true;  // remove map points that scans of the whole log saw through
  mapping::FreeSpaceConfig free_space;
  // DynamicMap evaluation: a ground-truth point is kept when M has a point within this distance
  // (the benchmark's 0.05 m is finer than our centroid-per-voxel map; we use the voxel size).
  double eval_min_dis_m = 0.1;
  int eval_point_stride = 10;  // every n-th ground-truth point is scored (speed)
};

struct MappingStageResult {
  mapping::MappingResult refined;
  mapping::StaticMap map;
  bool has_map_scores = false;
  eval::MapScores map_scores;
  double parked_kept_pct = 0;  // share of parked-vehicle points that M keeps, %
  mapping::FreeSpaceResult cleaned;
  double mapping_s = 0, map_s = 0;  // wall time: refinement, map building (cleaning included)
};

// scans: deskewed sensor-frame points per frame; moving: f_mos flags; poses: f_pose.
MappingStageResult runMapping(const io::Sequence& seq, const core::ScanSource& scans,
                              const core::ScanFlags& moving,
                              const std::vector<Eigen::Isometry3d>& poses,
                              const MappingStageConfig& config = {});

// DynamicMap SA/DA of a map: every eval_point_stride-th labelled point of every scan, placed in
// the world by the poses, is static or dynamic by its ground-truth label, and kept when the map
// has a point within eval_min_dis_m. has_labels: false when the log has no per-point labels;
// parked_kept_pct: SA over the parked (movable, static) vehicles.
eval::MapScores scoreMap(const io::Sequence& seq, const core::ScanSource& scans,
                         const std::vector<Eigen::Isometry3d>& poses,
                         const std::vector<Eigen::Vector3f>& map_points,
                         const MappingStageConfig& config, bool& has_labels,
                         double& parked_kept_pct);

}  // namespace unilips::pipeline
