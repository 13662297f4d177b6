#include "unilips/pipeline/mapping_stage.hpp"

#include <tbb/parallel_for.h>

#include <chrono>

#include "unilips/core/labels.hpp"
#include "unilips/pipeline/memory.hpp"
#include "unilips/pipeline/timing.hpp"

namespace unilips::pipeline {
eval::MapScores scoreMap(const io::Sequence& seq, const core::ScanSource& scans,
                         const std::vector<Eigen::Isometry3d>& poses,
                         const std::vector<Eigen::Vector3f>& map_points,
                         const MappingStageConfig& config, bool& has_labels,
                         double& parked_kept_pct) {
  // Scan by scan, in parallel batches (counts are integers: the order does not matter), so the
  // ground-truth map of the log is never held whole.
  has_labels = false;
  std::size_t first = 0;  // no labels at all (the usual log): no search structure is built
  while (first < scans.size() && !seq.labels(first)) ++first;
  if (first == scans.size()) return {};
  const eval::DynamicMapScorer scorer(map_points, config.eval_min_dis_m);
  eval::MapScores all, parked;
  constexpr std::size_t kBatch = 16;
  struct Part {
    bool labelled = false;
    eval::MapScores all, parked;
  };
  std::vector<Part> parts(kBatch);
  for (std::size_t b = first; b < scans.size(); b += kBatch) {
    const std::size_t e = std::min(scans.size(), b + kBatch);
    tbb::parallel_for(b, e, [&](std::size_t i) {
      Part& part = parts[i - b];
      part = Part{};
      const auto scan = scans.scan(i);
      if (scan->empty()) return;  // a skipped frame: its labels cannot be checked
      const auto labels = seq.labels(i);
      if (!labels || labels->size() != scan->size()) return;
      part.labelled = true;
      std::vector<Eigen::Vector3f> gt_points, parked_points;
      std::vector<uint8_t> gt_dynamic;
      const Eigen::Isometry3f T = poses[i].cast<float>();
      for (std::size_t k = 0; k < scan->size(); k += config.eval_point_stride) {
        const uint16_t sem = core::semanticOf((*labels)[k]);
        if (sem == core::label::kUnlabeled || sem == core::label::kOutlier) continue;
        gt_points.push_back(T * (*scan)[k]);
        gt_dynamic.push_back(core::isMoving(sem));
        if (core::isMovable(sem) && !core::isMoving(sem)) parked_points.push_back(gt_points.back());
      }
      scorer.add(gt_points, gt_dynamic, part.all);
      // Parked vehicles are movable but static: they must stay in the map.
      scorer.add(parked_points, std::vector<uint8_t>(parked_points.size(), 0), part.parked);
    });
    for (std::size_t i = b; i < e; ++i) {
      has_labels = has_labels || parts[i - b].labelled;
      eval::DynamicMapScorer::merge(parts[i - b].all, all);
      eval::DynamicMapScorer::merge(parts[i - b].parked, parked);
    }
  }
  if (!has_labels) return {};
  parked_kept_pct = parked.sa_pct;
  return all;
}

MappingStageResult runMapping(const io::Sequence& seq, const core::ScanSource& scans,
                              const core::ScanFlags& moving,
                              const std::vector<Eigen::Isometry3d>& poses,
                              const MappingStageConfig& config) {
  MappingStageResult r;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<double> frame_times(seq.numFrames());
  for (std::size_t i = 0; i < frame_times.size(); ++i) frame_times[i] = seq.frameTime(i);
  mapping::InertialPrior inertial;
  if (config.use_imu && !seq.imu().empty()) {
    inertial.imu = &seq.imu();
    inertial.T_lidar_imu = seq.T_lidar_imu();
    inertial.frame_times = &frame_times;
  }
  r.refined = mapping::refine(scans, moving, poses, config.mapping, inertial);
  // Poses relative to the first scan, as the odometry's.
  const Eigen::Isometry3d T0inv = r.refined.T_world_scan.front().inverse();
  for (auto& p : r.refined.T_world_scan) p = T0inv * p;
  r.mapping_s = secondsSince(t0);
  releaseFreedMemory();  // the keyframes' submaps and the pose graph
  t0 = std::chrono::steady_clock::now();
  r.map = mapping::buildStaticMap(scans, moving, r.refined.T_world_scan, config.map_voxel_m);
  releaseFreedMemory();  // the tile tables, freed piece by piece
  if (config.free_space_cleaning) {
    r.cleaned = mapping::removeSeenThrough(r.map, scans, r.refined.T_world_scan, config.free_space);
    releaseFreedMemory();
  }
  r.map_s = secondsSince(t0);
  r.map_scores = scoreMap(seq, scans, r.refined.T_world_scan, r.map.points, config,
                          r.has_map_scores, r.parked_kept_pct);
  return r;
}

}  // namespace unilips::pipeline
