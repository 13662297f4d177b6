#pragma once
// Multi-object tracker of §3.4: "a Kalman Filter based tracker, with constant velocity model
// including yaw dynamics". State [x, y, z, yaw, vx, vy, yaw_rate] in the world frame; the
// measurement is a detected box's centre and yaw. Per frame, tracks and detections are
// associated by the gated Hungarian solve (hungarian.hpp) on bird's-eye centre distance.
//
// Heading: a cuboid's yaw is ambiguous by pi, so each measured yaw is first moved by a multiple
// of pi to within pi/2 of the predicted yaw. Once a confirmed track's speed reaches
// heading_min_speed_mps, its yaw is turned by pi whenever it points against the velocity (the
// front is where the object goes); the first such decision also re-orients the states recorded
// before it. Objects that reverse keep their heading flipped (not modelled).
// Size: per dimension, the size_quantile quantile of the last size_window measured sizes (an
// upper quantile, because partly seen objects give boxes that are too small, while a max
// would follow merged clusters).
// Class: the most frequent label among the track's detections (ties: the first seen).
#include <cstdint>
#include <optional>
#include <vector>

#include "unilips/core/box.hpp"

namespace unilips::boxes {

struct TrackerConfig {
  // Association: a detection may match a track when its bird's-eye centre distance to the
  // track's prediction is at most gate_m + gate_per_speed_s * predicted speed. A track with a
  // single hit has no velocity yet: it accepts detections within gate_m + max_birth_speed_mps
  // * dt instead.
  double gate_m = 2.0;              // m
  double gate_per_speed_s = 0.1;    // s (m of gate per m/s of speed)
  double max_birth_speed_mps = 30;  // m/s
  int min_hits = 3;                 // consecutive matched frames until a track is confirmed
  int max_misses = 5;  // a confirmed track survives this many consecutive unmatched frames
  // (one more ends it; a tentative track ends at its first unmatched frame)
  // Kalman filter: measurement noise (1 sigma).
  double position_noise_m = 0.3;  // m, detected centre x and y
  double height_noise_m = 0.2;    // m, detected centre z
  double yaw_noise_rad = 0.2;     // rad, detected yaw after the pi alignment
  // Process noise: piecewise constant accelerations (1 sigma).
  double acceleration_noise_mps2 = 3.0;        // m/s^2, x and y
  double yaw_acceleration_noise_radps2 = 1.5;  // rad/s^2
  double height_rate_noise_mps = 0.5;          // m/s, random walk of z
  // Initial uncertainty of what one detection does not measure.
  double initial_speed_sigma_mps = 10.0;      // m/s, vx and vy
  double initial_yaw_rate_sigma_radps = 0.5;  // rad/s
  double heading_min_speed_mps = 1.5;  // m/s: faster confirmed tracks head along their velocity
  int size_window = 20;                // recent measured sizes per track
  double size_quantile = 0.75;         // per-dimension quantile of them, in [0, 1]
};

struct TrackState {
  int frame = 0;          // index into the detections
  double time_s = 0;      // frame_times_s[frame]
  core::Box3 box;         // world frame; velocity_xy, label and track_id filled
  bool measured = false;  // a detection was matched in this frame (else: the prediction)
  std::optional<core::Box3> detection;  // the matched detection as given (measured states)
};

struct Track {
  int id = 0;                      // 1.. in order of birth
  uint16_t label = 0;              // most frequent label of its detections
  std::vector<TrackState> states;  // consecutive frames, first to last measured one
};

// detections[k]: the boxes of frame k in the WORLD frame (velocity zero); frame_times_s[k] its
// time, strictly increasing. Returns the confirmed tracks (at least min_hits matched frames),
// ordered by id. States of matched frames hold the filtered state (box score and num_points of
// the detection); frames in between without a match hold the prediction (num_points 0).
// Throws std::invalid_argument when the sizes differ or the times do not increase.
std::vector<Track> trackBoxes(const std::vector<std::vector<core::Box3>>& detections,
                              const std::vector<double>& frame_times_s,
                              const TrackerConfig& config = {});

}  // namespace unilips::boxes
