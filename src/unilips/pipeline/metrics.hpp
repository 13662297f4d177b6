#pragma once
// metrics.json figures of the LiDAR branch against a sequence's ground truth: one flat key per
// figure (DESIGN.md "Evaluation"); percentages 0-100, metres, seconds.
#include <map>
#include <string>

#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/boxes_stage.hpp"
#include "unilips/pipeline/densify_stage.hpp"
#include "unilips/pipeline/fusion_stage.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/pipeline/mapping_stage.hpp"

namespace unilips::pipeline {

using Metrics = std::map<std::string, double>;

// odometry.* against the reference trajectory (when present), mos_init.* against per-point
// labels (when present), runtime.*.
Metrics lidarBranchMetrics(const io::Sequence& seq, const LidarBranchResult& result);

// mapping.* (refined poses against the reference), map.* (DynamicMap SA/DA/AA/HA of M when the
// log has labels), runtime.mapping_s; added to `metrics`.
void addMappingMetrics(const io::Sequence& seq, const MappingStageResult& result, Metrics& metrics);

// semantics.miou_lifted / _no_occlusion (SemanticKITTI 19 classes over the points inside the
// camera view, when the log has labels), per-class semantics.iou_lifted.<class>,
// lifting.occluded_pct, runtime.lifting_s; nothing when the stage did not run.
void addImageMetrics(const ImageStageResult& result, Metrics& metrics);

// semantics.miou_propagated / _final (in the camera view, comparable with miou_lifted) and
// *_all (every point), semantics.cat_miou_final / classes11_miou_final, mos.iou, map.* of
// M_refined (the M before the IWU moves to map_init.*), runtime.fusion_s.
void addFusionMetrics(const FusionStageResult& result, Metrics& metrics);

// boxes.map / nds / ate_m / ase / aoe_rad / ave_mps (nuScenes, moving ground-truth boxes),
// boxes.map_6m / nds_6m (the paper's single 6 m threshold within 250 m), the same with
// _unsmoothed for the tracker's boxes (ablation without the spline), boxes.tracks,
// runtime.boxes_s.
void addBoxesMetrics(const BoxesStageResult& result, Metrics& metrics);

// depth.mae_<lo>_<hi> / rmse / coverage_pct of the dense depth maps per ground-truth depth bin
// (and depth.raw_* for the raw scan's), depth.density_ratio (all points within the last edge)
// and depth.density_ratio_<lo>_<hi>, runtime.densify_s.
void addDensifyMetrics(const DensifyStageResult& result, Metrics& metrics);

std::string metricsJson(const Metrics& metrics);

}  // namespace unilips::pipeline
