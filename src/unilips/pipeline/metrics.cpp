#include "unilips/pipeline/metrics.hpp"

#include <nlohmann/json.hpp>

#include "unilips/eval/mos.hpp"
#include "unilips/eval/odometry.hpp"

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
    if (r.moving[i].empty()) continue;  // a skipped frame
    const auto gt = seq.labels(i);
    if (gt && gt->size() == r.moving[i].size()) mos.addFlags(r.moving[i], *gt);
  }
  if (mos.defined()) m["mos_init.iou"] = mos.iouPct();
  return m;
}

std::string metricsJson(const Metrics& metrics) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [k, v] : metrics) j[k] = v;
  return j.dump(2) + "\n";
}

}  // namespace unilips::pipeline
