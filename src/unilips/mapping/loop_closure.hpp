#pragma once
// Loop closure between keyframes: candidates by position proximity in the current estimate,
// verified by registering the query keyframe to the candidate's local submap (the candidate and
// a few neighbouring keyframes, static points only).
#include <Eigen/Geometry>
#include <vector>

#include "unilips/mapping/keyframe.hpp"

namespace unilips::mapping {

struct LoopClosureConfig {
  double loop_radius_m = 10.0;       // candidate when the estimated positions are closer than this
  int min_gap_frames = 50;           // ... and the scan indices differ by more than this
  int max_candidates_per_query = 1;  // nearest candidates verified per query keyframe
  int submap_neighbours = 2;         // keyframes on each side of the candidate in its submap
  // Drift leaves a heading error that point-to-point ICP may not recover from: the coarse rounds
  // (distances >= fine_from_m) start from the estimate turned by each of these yaw offsets, deg,
  // and the fine rounds continue from the hypothesis with the best fitness.
  std::vector<double> yaw_hypotheses_deg = {0, -4, 4, -8, 8};
  double fine_from_m = 1.0;
  int coarse_iterations = 40;  // ICP iterations per coarse round and hypothesis
  // After a verified loop at query keyframe q, the queries q+1 .. q+skip_after_loop are not
  // verified (their loops would mostly repeat it).
  int skip_after_loop = 2;
  // Verification: accepted when at least this share of the query's points has a submap point
  // within RegistrationConfig::inlier_m, their RMS distance is below max_rmse_m and at least
  // min_inliers points matched.
  double min_fitness = 0.6;  // sim loop: true loops 0.61-0.85, a corridor-slid false one 0.51
  double max_rmse_m = 0.15;
  std::size_t min_inliers = 500;
  RegistrationConfig registration;
};

struct LoopCandidate {
  int query = 0;      // keyframe index (the later one)
  int candidate = 0;  // keyframe index (the earlier one)
  double distance_m = 0;
};

struct LoopEdge {
  int query = 0;  // keyframe indices
  int candidate = 0;
  int query_frame = 0;  // scan indices
  int candidate_frame = 0;
  Eigen::Isometry3d T_candidate_query = Eigen::Isometry3d::Identity();  // verified
  double fitness = 0;  // share of query points with a submap point within inlier_m
  double rmse_m = 0;   // RMS distance of those points
  std::size_t inliers = 0;
  bool accepted = false;
};

// Pairs (query, candidate) with query > candidate, ordered by query, nearest first.
std::vector<LoopCandidate> findLoopCandidates(const std::vector<Keyframe>& keyframes,
                                              const LoopClosureConfig& config = {});

// Registers the query keyframe to the candidate's submap, starting from the estimated relative
// pose; accepted says whether it passed the thresholds.
LoopEdge verifyLoop(const std::vector<Keyframe>& keyframes, const LoopCandidate& candidate,
                    const LoopClosureConfig& config = {});

// Candidates, verified; returns the accepted edges.
std::vector<LoopEdge> detectLoops(const std::vector<Keyframe>& keyframes,
                                  const LoopClosureConfig& config = {});

}  // namespace unilips::mapping
