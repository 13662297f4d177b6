#pragma once
// KITTI odometry metrics (../shared/METRICS.md, "Odometry — KITTI"): relative segment errors over
// fixed path lengths (devkit formula), ATE after a closed-form SE(3) alignment, the unaligned
// rotation RMSE and the end-point drift. Poses are world-from-sensor, one per frame, estimate P_i
// and ground truth G_i in the same sensor frame (convert KITTI camera-0 poses to the lidar frame
// with inv(Tr) * P * Tr before calling).
#include <Eigen/Geometry>
#include <vector>

namespace unilips::eval {

struct SegmentError {
  double length_m = 0.0;         // nominal segment length L, m
  double t_err_pct = 0.0;        // mean ‖trans(E)‖ / L over the segments of this length, %
  double r_err_deg_per_m = 0.0;  // mean rotation angle of E / L, deg/m
  int count = 0;                 // segments of this length (always > 0 in per_length)
};

struct OdometryErrors {
  // One entry per evaluated length that has at least one segment, in ascending length order.
  std::vector<SegmentError> per_length;
  double t_rel_pct = 0.0;        // pooled: mean t_err over all segments of all lengths, %
  double r_rel_deg_per_m = 0.0;  // pooled: mean r_err over all segments of all lengths, deg/m
  int segments = 0;              // total segments over all lengths
  double ate_m = 0.0;            // position RMSE after alignSE3(estimate -> ground truth), m
  // RMSE of the rotation angle of inv(G_i) * P_i, no alignment, deg (angle from atan2 of the
  // axis and trace parts, exact near zero; equal to the acos formula otherwise).
  double ate_rot_deg_unaligned = 0.0;
  // End-point drift: the estimate is re-anchored so that its first pose equals the first GT pose
  // (P'_i = G_0 * inv(P_0) * P_i; a no-op when both start at identity), then
  // ‖trans(P'_last) − trans(G_last)‖ / path_length_m * 100, in %; 0 when the path length is 0.
  double final_drift_pct = 0.0;
  double path_length_m = 0.0;  // ground-truth path length (sum of frame-to-frame distances), m
};

struct OdometryEvalConfig {
  // Segment lengths along the ground-truth path, m (KITTI devkit: 100, 200, ..., 800).
  std::vector<double> lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  // A segment starts every step_frames frames. METRICS.md: we start segments at EVERY frame
  // (step 1); the KITTI devkit uses 10. Set 10 to reproduce devkit figures exactly. Must be >= 1.
  int step_frames = 1;
  // "Short logs" rule: when the ground-truth path is no longer than the shortest entry of
  // lengths_m (so not a single segment of the configured lengths fits: a segment needs
  // path(j) > path(i) + L), the lengths 10, 20 and 50 m are evaluated as well. Longer logs keep
  // exactly lengths_m, so figures stay comparable with the devkit (e.g. KITTI 04, ~394 m, is
  // scored on 100-300 m only).
  bool add_short_lengths = true;
};

// Relative (segment) errors, ATE, unaligned rotation RMSE and end-point drift. Segment for start
// i (every step_frames) and length L: the first j with path(j) > path(i) + L (no segment if none),
// E = inv(inv(P_i) P_j) * (inv(G_i) G_j), t_err = ‖trans(E)‖ / L,
// r_err = acos(clamp((trace(R_E) − 1) / 2, −1, 1)) / L (the devkit formula; it resolves angles
// only to ~1e-8 rad, so a perfect estimate can show r_err ~1e-9 deg/m). Throws
// std::invalid_argument when the sizes differ or step_frames < 1. Empty or single-pose inputs give
// all zeros.
OdometryErrors evaluateOdometry(const std::vector<Eigen::Isometry3d>& estimate,
                                const std::vector<Eigen::Isometry3d>& ground_truth,
                                const OdometryEvalConfig& config = {});

// Closed-form rigid alignment (Horn / Umeyama without scale, SVD with the reflection fix): the
// rotation + translation T minimising sum ‖T * src_i − dst_i‖². Always a proper rotation
// (det = +1). Throws std::invalid_argument when the sizes differ; identity for empty input, a
// pure translation for a single point. Degenerate (collinear) sets get one of the optimal
// solutions.
Eigen::Isometry3d alignSE3(const std::vector<Eigen::Vector3d>& src,
                           const std::vector<Eigen::Vector3d>& dst);

}  // namespace unilips::eval
