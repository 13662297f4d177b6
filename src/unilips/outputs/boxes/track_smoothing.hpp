#pragma once
// Trajectory refinement of §3.4: per track, smoothing splines for x(t), y(t) (and z(t)) that
// minimise e_position, and for cos(yaw)(t), sin(yaw)(t) that minimise e_yaw, each plus a
// smoothness penalty; the boxes are re-sampled from the splines at the track's frame times.
//
// Model: uniform cubic B-splines (knots at most knot_spacing_s apart over the track's span).
// Per channel the cost is sum_j w_j (f(t_j) - d_j)^2 / sigma^2 + (1 / psd) * integral f''(t)^2
// dt, the integral taken as the second differences of the control points (a P-spline). Both
// terms are quadratic in the control points, so the minimiser is one linear least-squares solve
// (normal equations, Eigen LDLT), shared by the channels of the same weights; no iterative
// solver is needed. The penalty's null space is motion at constant velocity, so sparse data
// tend to a straight-line fit: two states give the line through them.
// Heading: the input yaws are first made continuous modulo pi (each moved by a multiple of pi
// next to its predecessor), so pi flips left by the tracker do not harm the fit; the sign of the
// whole track then follows the position spline's velocity where the object moves faster than
// heading_min_speed_mps, else the majority of the input headings.
// Short tracks: one state (or all states at one time) is returned unchanged but for the size,
// label and track id.
#include <cstddef>
#include <vector>

#include "unilips/outputs/boxes/tracker.hpp"

namespace unilips::boxes {

struct SmoothingConfig {
  double knot_spacing_s = 0.5;             // s, the largest distance between spline knots
  double position_sigma_m = 0.3;           // m, expected error of the input centres
  double position_acceleration_psd = 2.0;  // m^2/s^3, larger: follows accelerations more
  double yaw_sigma = 0.17;                 // expected error of cos(yaw), sin(yaw) (~ rad of yaw)
  double yaw_acceleration_psd = 0.02;      // 1/s^3, larger: follows yaw changes more
  double unmeasured_weight = 0.0;          // data weight of predicted states (measured: 1)
  double heading_min_speed_mps = 1.5;      // m/s, states this fast vote for the heading sign
  double size_quantile = 0.75;             // per dimension, quantile of the measured sizes
  // Fit the states' matched detections (TrackState::detection, the paper's measured positions
  // and yaws) where they hold one; else, and when false, the state boxes (the filter output).
  bool fit_detections = true;
};

// Same states (frames, times, measured flags, detections, scores, point counts) with centre,
// yaw and velocity_xy from the splines; size constant over the track (size_quantile of the
// measured sizes); label and track_id from the track. The data fitted are, per measured state,
// its detection (see fit_detections; a detection's yaw is taken modulo pi next to the state's
// yaw, which carries the tracker's heading), per unmeasured state its box (unmeasured_weight).
Track smoothTrack(const Track& track, const SmoothingConfig& config = {});
std::vector<Track> smoothTracks(const std::vector<Track>& tracks,
                                const SmoothingConfig& config = {});

// World-frame boxes per frame 0..num_frames-1 (states beyond are dropped), in track order, with
// track_id and label of their track and moving = true.
std::vector<std::vector<core::Box3>> boxesPerFrame(const std::vector<Track>& tracks,
                                                   std::size_t num_frames);

}  // namespace unilips::boxes
