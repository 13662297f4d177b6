#include "unilips/mapping/loop_closure.hpp"

#include <algorithm>
#include <cmath>

namespace unilips::mapping {

std::vector<LoopCandidate> findLoopCandidates(const std::vector<Keyframe>& keyframes,
                                              const LoopClosureConfig& config) {
  std::vector<LoopCandidate> out;
  const int n = static_cast<int>(keyframes.size());
  for (int q = 0; q < n; ++q) {
    std::vector<LoopCandidate> near;
    const Eigen::Vector3d pq = keyframes[q].T_world.translation();
    for (int c = 0; c < q; ++c) {
      if (keyframes[q].frame - keyframes[c].frame <= config.min_gap_frames) continue;
      const double d = (keyframes[c].T_world.translation() - pq).norm();
      if (d < config.loop_radius_m) near.push_back({q, c, d});
    }
    std::sort(near.begin(), near.end(),
              [](const auto& a, const auto& b) { return a.distance_m < b.distance_m; });
    if (static_cast<int>(near.size()) > config.max_candidates_per_query)
      near.resize(std::max(config.max_candidates_per_query, 0));
    out.insert(out.end(), near.begin(), near.end());
  }
  return out;
}

LoopEdge verifyLoop(const std::vector<Keyframe>& keyframes, const LoopCandidate& candidate,
                    const LoopClosureConfig& config) {
  const Keyframe& q = keyframes.at(candidate.query);
  const Keyframe& c = keyframes.at(candidate.candidate);
  const core::VoxelHashMap submap =
      buildSubmap(keyframes, candidate.candidate - config.submap_neighbours,
                  candidate.candidate + config.submap_neighbours, c.T_world, config.registration);
  const Eigen::Isometry3d estimate = c.T_world.inverse() * q.T_world;
  RegistrationConfig coarse = config.registration, fine = config.registration;
  coarse.max_correspondence_m.clear();
  fine.max_correspondence_m.clear();
  coarse.icp.max_iterations = config.coarse_iterations;
  for (const double d : config.registration.max_correspondence_m)
    (d > config.fine_from_m ? coarse : fine).max_correspondence_m.push_back(d);
  Alignment best;
  best.fitness = -1;
  std::vector<double> yaws = config.yaw_hypotheses_deg;
  if (yaws.empty()) yaws.push_back(0);
  for (const double yaw_deg : yaws) {
    const Eigen::Isometry3d initial =
        estimate * Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ());
    const Alignment h = alignToSubmap(q, submap, initial, coarse);
    if (h.fitness > best.fitness) best = h;
  }
  Alignment a = alignToSubmap(q, submap, best.T_map_source, fine);
  a.iterations += best.iterations;
  LoopEdge e;
  e.query = candidate.query;
  e.candidate = candidate.candidate;
  e.query_frame = q.frame;
  e.candidate_frame = c.frame;
  e.T_candidate_query = a.T_map_source;
  e.fitness = a.fitness;
  e.rmse_m = a.rmse_m;
  e.inliers = a.inliers;
  e.accepted = a.fitness >= config.min_fitness && a.rmse_m <= config.max_rmse_m &&
               a.inliers >= config.min_inliers;
  return e;
}

std::vector<LoopEdge> detectLoops(const std::vector<Keyframe>& keyframes,
                                  const LoopClosureConfig& config) {
  std::vector<LoopEdge> out;
  for (const auto& cand : findLoopCandidates(keyframes, config)) {
    if (!out.empty() && cand.query <= out.back().query + config.skip_after_loop) continue;
    LoopEdge e = verifyLoop(keyframes, cand, config);
    if (e.accepted) out.push_back(e);
  }
  return out;
}

}  // namespace unilips::mapping
