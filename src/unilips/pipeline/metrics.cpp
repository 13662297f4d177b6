#include "unilips/pipeline/metrics.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "unilips/core/labels.hpp"
#include "unilips/eval/mos.hpp"
#include "unilips/eval/odometry.hpp"
#include "unilips/eval/semantic.hpp"
#include "unilips/eval/semantic_reductions.hpp"

namespace unilips::pipeline {

Metrics lidarBranchMetrics(const io::Sequence& seq, const LidarBranchResult& r) {
  Metrics m;
  const double frames = static_cast<double>(seq.numFrames());
  m["runtime.odometry_s"] = r.odometry_s;
  m["runtime.mos_init_s"] = r.mos_s;
  m["runtime.odometry_frames_per_s"] = r.odometry_s > 0 ? frames / r.odometry_s : 0;
  if (const auto ref = seq.referencePoses(); ref && ref->size() == r.poses.size()) {
    eval::OdometryEvalConfig cfg;  // 100-800 m, plus 10/20/50 m for logs shorter than 100 m
    const eval::OdometryErrors e = eval::evaluateOdometry(r.poses, *ref, cfg);
    m["odometry.t_rel_pct"] = e.t_rel_pct;
    m["odometry.r_rel_deg_per_m"] = e.r_rel_deg_per_m;
    m["odometry.ate_m"] = e.ate_m;
    m["odometry.final_drift_pct"] = e.final_drift_pct;
    m["odometry.path_length_m"] = e.path_length_m;
  }
  eval::MosConfusion mos;
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    if (r.moving.count(i) == 0) continue;  // a skipped frame
    const auto gt = seq.labels(i);
    if (gt && gt->size() == r.moving.count(i)) mos.addFlags(r.moving[i], *gt);
  }
  if (mos.defined()) m["mos_init.iou"] = mos.iouPct();
  return m;
}

void addMappingMetrics(const io::Sequence& seq, const MappingStageResult& r, Metrics& m) {
  m["runtime.mapping_s"] = r.mapping_s;
  m["runtime.static_map_s"] = r.map_s;
  m["mapping.loops"] = static_cast<double>(r.refined.loops.size());
  m["mapping.inertial_edges"] = static_cast<double>(r.refined.inertial_edges);
  m["map.points"] = static_cast<double>(r.map.points.size());
  m["map.removed_seen_through"] = static_cast<double>(r.cleaned.removed);
  if (const auto ref = seq.referencePoses(); ref && ref->size() == r.refined.T_world_scan.size()) {
    const eval::OdometryErrors e = eval::evaluateOdometry(r.refined.T_world_scan, *ref, {});
    m["mapping.t_rel_pct"] = e.t_rel_pct;
    m["mapping.ate_m"] = e.ate_m;
    m["mapping.final_drift_pct"] = e.final_drift_pct;
  }
  if (r.has_map_scores) {
    m["map.sa"] = r.map_scores.sa_pct;
    m["map.da"] = r.map_scores.da_pct;
    m["map.aa"] = r.map_scores.aa_pct;
    m["map.ha"] = r.map_scores.ha_pct;
    m["map.sa_parked"] = r.parked_kept_pct;
  }
}

void addImageMetrics(const ImageStageResult& r, Metrics& m) {
  if (!r.ran) return;
  m["runtime.lifting_s"] = r.lifting_s;
  m["lifting.points_inside"] = static_cast<double>(r.points_inside);
  m["lifting.occluded_pct"] =
      r.points_inside ? 100.0 * static_cast<double>(r.points_occluded) / r.points_inside : 0;
  if (!r.has_scores) return;
  const eval::IoUResult with = eval::computeIoU(r.with_mask);
  m["semantics.miou_lifted"] = with.miou_pct;
  m["semantics.miou_lifted_no_occlusion"] = eval::computeIoU(r.without_mask).miou_pct;
  for (int c = 1; c < eval::kNumTrainClasses; ++c)
    if (with.defined[c])
      m["semantics.iou_lifted." + std::string(eval::trainClassName(c))] = with.iou_pct[c];
}

void addBoxesMetrics(const BoxesStageResult& r, Metrics& m) {
  if (!r.ran) return;
  m["runtime.boxes_s"] = r.detect_s + r.track_s + r.smooth_s;
  m["boxes.tracks"] = static_cast<double>(r.tracks.size());
  if (!r.has_scores) return;
  const auto put = [&m](const std::string& suffix, const eval::DetectionMetrics& d,
                        const eval::DetectionMetrics& d6) {
    m["boxes.map" + suffix] = d.map_pct;
    m["boxes.nds" + suffix] = d.nds_pct;
    m["boxes.ate_m" + suffix] = d.mate_m;
    m["boxes.ase" + suffix] = d.mase;
    m["boxes.aoe_rad" + suffix] = d.maoe_rad;
    m["boxes.ave_mps" + suffix] = d.mave_mps;
    m["boxes.map_6m" + suffix] = d6.map_pct;
    m["boxes.nds_6m" + suffix] = d6.nds_pct;
  };
  put("", r.metrics, r.metrics_6m);
  put("_unsmoothed", r.metrics_unsmoothed, r.metrics_unsmoothed_6m);
  for (const auto& c : r.metrics.per_class)
    m["boxes.ap." + std::string(core::labelName(c.label))] = c.ap_pct;
}

void addDensifyMetrics(const DensifyStageResult& r, Metrics& m) {
  if (!r.ran) return;
  m["runtime.densify_s"] = r.densify_s;
  m["depth.density_ratio"] = r.density_ratio_all;
  const auto bin = [](double lo, double hi) { return fmt::format("_{:g}_{:g}", lo, hi); };
  for (std::size_t b = 0; b < r.dense_depth.size(); ++b) {
    const eval::DepthBinMetrics& d = r.dense_depth[b];
    const eval::DepthBinMetrics& w = r.raw_depth[b];
    const std::string k = bin(d.lo_m, d.hi_m);
    m["depth.mae" + k] = d.mae_m;
    m["depth.rmse" + k] = d.rmse_m;
    m["depth.coverage_pct" + k] = 100.0 * d.coverage;
    m["depth.raw_mae" + k] = w.mae_m;
    m["depth.raw_rmse" + k] = w.rmse_m;
    m["depth.raw_coverage_pct" + k] = 100.0 * w.coverage;
    if (b < r.density_ratio.size()) m["depth.density_ratio" + k] = r.density_ratio[b];
  }
}

void addFusionMetrics(const FusionStageResult& r, Metrics& m) {
  m["runtime.fusion_s"] = r.accumulate_s + r.propagate_s + r.iwu_s + r.outputs_s;
  m["runtime.accumulation_s"] = r.accumulate_s;
  m["runtime.propagation_s"] = r.propagate_s;
  m["runtime.iwu_s"] = r.iwu_s;
  m["map_refined.points"] = static_cast<double>(r.refined_points);
  if (r.has_map_scores) {
    for (const char* k : {"sa", "da", "aa", "ha", "sa_parked"}) {
      const std::string key = std::string("map.") + k;
      if (m.count(key)) m["map_init." + std::string(k)] = m[key];
    }
    m["map.sa"] = r.map_scores.sa_pct;
    m["map.da"] = r.map_scores.da_pct;
    m["map.aa"] = r.map_scores.aa_pct;
    m["map.ha"] = r.map_scores.ha_pct;
    m["map.sa_parked"] = r.parked_kept_pct;
  }
  if (!r.has_scores) return;
  if (r.mos.defined()) m["mos.iou"] = r.mos.iouPct();
  if (!r.has_semantics) return;
  m["semantics.miou_propagated"] = eval::computeIoU(r.propagated_in_view).miou_pct;
  m["semantics.miou_propagated_all"] = eval::computeIoU(r.propagated_all).miou_pct;
  const eval::IoUResult final_view = eval::computeIoU(r.final_in_view);
  m["semantics.miou_final"] = final_view.miou_pct;
  m["semantics.miou_final_all"] = eval::computeIoU(r.final_all).miou_pct;
  m["semantics.cat_miou_final"] =
      eval::computeReducedIoU(r.final_in_view, eval::categories6()).miou_pct;
  m["semantics.classes11_miou_final"] =
      eval::computeReducedIoU(r.final_in_view, eval::classes11()).miou_pct;
  for (int c = 1; c < eval::kNumTrainClasses; ++c)
    if (final_view.defined[c])
      m["semantics.iou_final." + std::string(eval::trainClassName(c))] = final_view.iou_pct[c];
}

std::string metricsJson(const Metrics& metrics) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [k, v] : metrics) j[k] = v;
  return j.dump(2) + "\n";
}

}  // namespace unilips::pipeline
