// smoothTrack on tracks with known truth: a straight and a turning (constant yaw rate) object
// with noisy centres (0.2 m), noisy yaws (10 deg) and unresolved pi flips; the same turn through
// the tracker (the splines then fit its matched detections, flips resolved by the tracker's
// heading); short tracks; gaps; boxesPerFrame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "unilips/outputs/boxes/track_smoothing.hpp"

using namespace unilips;
using boxes::Track;
using boxes::TrackState;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.1;

double angleError(double a, double b, double period) {
  return std::abs(std::remainder(a - b, period));
}

// Planar motion at constant speed and yaw rate (a straight line when the rate is zero).
struct Motion {
  Eigen::Vector2d start;
  double heading0, speed, yaw_rate;
  double heading(double t) const { return heading0 + yaw_rate * t; }
  Eigen::Vector2d velocity(double t) const {
    return speed * Eigen::Vector2d(std::cos(heading(t)), std::sin(heading(t)));
  }
  Eigen::Vector2d at(double t) const {
    if (yaw_rate == 0) return start + velocity(0) * t;
    const double r = speed / yaw_rate;
    return start + r * Eigen::Vector2d(std::sin(heading(t)) - std::sin(heading0),
                                       std::cos(heading0) - std::cos(heading(t)));
  }
};

struct Errors {
  double raw_yaw = 0, yaw = 0, raw_position = 0, position = 0, velocity = 0;  // RMS
};

// Noisy measured track of n frames: centres sigma 0.2 m, yaws sigma 10 deg, a fraction of the
// yaws turned by pi (not resolved), partly seen (too small) sizes.
Track noisyTrack(const Motion& m, int n, double flip_fraction, std::mt19937& rng) {
  std::normal_distribution<double> pos(0, 0.2), yaw(0, 10 * kPi / 180);
  std::bernoulli_distribution flip(flip_fraction), partial(0.3);
  Track track;
  track.id = 7;
  track.label = 10;
  for (int k = 0; k < n; ++k) {
    TrackState s;
    s.frame = k + 3;
    s.time_s = (k + 3) * kDt;
    s.measured = true;
    const Eigen::Vector2d p = m.at(s.time_s);
    s.box.centre = Eigen::Vector3d(p.x() + pos(rng), p.y() + pos(rng), 0.9);
    s.box.yaw = m.heading(s.time_s) + yaw(rng) + (flip(rng) ? kPi : 0);
    s.box.size_lwh = partial(rng) ? Eigen::Vector3d(3.0, 1.5, 1.6) : Eigen::Vector3d(4.5, 1.9, 1.6);
    track.states.push_back(s);
  }
  return track;
}

Errors compare(const Track& raw, const Track& smooth, const Motion& m) {
  Errors e;
  const double n = static_cast<double>(raw.states.size());
  for (std::size_t j = 0; j < raw.states.size(); ++j) {
    const double t = raw.states[j].time_s;
    const double raw_yaw = angleError(raw.states[j].box.yaw, m.heading(t), kPi);     // axis only
    const double yaw = angleError(smooth.states[j].box.yaw, m.heading(t), 2 * kPi);  // heading
    e.raw_yaw += raw_yaw * raw_yaw / n;
    e.yaw += yaw * yaw / n;
    e.raw_position += (raw.states[j].box.centre.head<2>() - m.at(t)).squaredNorm() / n;
    e.position += (smooth.states[j].box.centre.head<2>() - m.at(t)).squaredNorm() / n;
    e.velocity += (smooth.states[j].box.velocity_xy - m.velocity(t)).squaredNorm() / n;
  }
  e.raw_yaw = std::sqrt(e.raw_yaw) * 180 / kPi;
  e.yaw = std::sqrt(e.yaw) * 180 / kPi;
  e.raw_position = std::sqrt(e.raw_position);
  e.position = std::sqrt(e.position);
  e.velocity = std::sqrt(e.velocity);
  return e;
}

// Over 20 noise draws: the smoothed heading (modulo 2 pi, although 20 % of the input yaws are
// flipped) within 3 deg RMS on average and 5 deg in each draw, and better than the raw axis
// (modulo pi) in each; position and velocity errors likewise.
void expectSmoothBeatsRaw(const Motion& m, const char* name, unsigned seed) {
  constexpr int kDraws = 20;
  Errors mean, worst;
  for (int draw = 0; draw < kDraws; ++draw) {
    std::mt19937 rng(seed + draw);
    const Track raw = noisyTrack(m, 80, 0.2, rng);
    const Track smooth = boxes::smoothTrack(raw);
    ASSERT_EQ(smooth.states.size(), raw.states.size());
    for (std::size_t j = 0; j < raw.states.size(); ++j) {
      EXPECT_EQ(smooth.states[j].frame, raw.states[j].frame);
      EXPECT_EQ(smooth.states[j].box.track_id, 7);
      EXPECT_DOUBLE_EQ(smooth.states[j].box.size_lwh.x(), 4.5);  // the 0.75 quantile, constant
    }
    const Errors e = compare(raw, smooth, m);
    EXPECT_LT(e.yaw, 5.0) << name << " draw " << draw;
    EXPECT_LT(e.yaw, e.raw_yaw) << name << " draw " << draw;
    EXPECT_LT(e.position, 0.6 * e.raw_position) << name << " draw " << draw;
    EXPECT_LT(e.velocity, 0.5) << name << " draw " << draw;  // m/s
    mean.raw_yaw += e.raw_yaw / kDraws;
    mean.yaw += e.yaw / kDraws;
    mean.raw_position += e.raw_position / kDraws;
    mean.position += e.position / kDraws;
    mean.velocity += e.velocity / kDraws;
    worst.yaw = std::max(worst.yaw, e.yaw);
    worst.position = std::max(worst.position, e.position);
    worst.velocity = std::max(worst.velocity, e.velocity);
  }
  std::printf(
      "    %s, mean (worst) of %d draws: yaw RMS %.2f (%.2f) deg, raw %.2f mod pi; position "
      "RMS %.3f (%.3f) m, raw %.3f; velocity RMS %.3f (%.3f) m/s\n",
      name, kDraws, mean.yaw, worst.yaw, mean.raw_yaw, mean.position, worst.position,
      mean.raw_position, mean.velocity, worst.velocity);
  EXPECT_LT(mean.yaw, 3.0);       // deg
  EXPECT_LT(mean.velocity, 0.3);  // m/s
}

}  // namespace

TEST(TrackSmoothing, StraightTrackBeatsRawDetections) {
  expectSmoothBeatsRaw({{10, 5}, 0.7, 10.0, 0.0}, "straight", 11);
}

TEST(TrackSmoothing, TurningTrackBeatsRawDetections) {
  expectSmoothBeatsRaw({{-5, 2}, -1.0, 8.0, 0.3}, "turning", 21);
}

TEST(TrackSmoothing, RefinesTrackerOutput) {
  // The turn through the tracker (which resolves the flips), then the splines.
  std::mt19937 rng(12);
  const Motion m{{-5, 2}, -1.0, 8.0, 0.3};
  const Track raw = noisyTrack(m, 80, 0.2, rng);
  std::vector<std::vector<core::Box3>> dets;
  std::vector<double> times;
  for (const TrackState& s : raw.states) {
    dets.push_back({s.box});
    times.push_back(s.time_s);
  }
  const std::vector<Track> tracked = boxes::trackBoxes(dets, times);
  ASSERT_EQ(tracked.size(), 1u);
  ASSERT_EQ(tracked[0].states.size(), raw.states.size());
  const Errors filtered = compare(raw, tracked[0], m);
  const Errors smooth = compare(raw, boxes::smoothTrack(tracked[0]), m);
  boxes::SmoothingConfig states_only;
  states_only.fit_detections = false;
  const Errors of_states = compare(raw, boxes::smoothTrack(tracked[0], states_only), m);
  std::printf(
      "    tracker then splines: yaw RMS %.2f deg (tracker %.2f, splines on its states "
      "%.2f), position RMS %.3f m (%.3f, %.3f), velocity RMS %.3f m/s (%.3f, %.3f)\n",
      smooth.yaw, filtered.yaw, of_states.yaw, smooth.position, filtered.position,
      of_states.position, smooth.velocity, filtered.velocity, of_states.velocity);
  EXPECT_LT(smooth.yaw, 3.0);
  EXPECT_LT(smooth.yaw, filtered.yaw);
  EXPECT_LT(smooth.position, filtered.position);
  EXPECT_LT(smooth.velocity, filtered.velocity);
  // The splines fit the measured positions (§3.4), not the filter's: that is what pays.
  EXPECT_LT(smooth.position, of_states.position);
}

TEST(TrackSmoothing, ShortTracks) {
  Track one;
  one.id = 3;
  one.label = 30;
  TrackState s;
  s.frame = 4;
  s.time_s = 0.4;
  s.measured = true;
  s.box.centre = Eigen::Vector3d(1, 2, 3);
  s.box.yaw = 0.3;
  s.box.velocity_xy = Eigen::Vector2d(0.5, -0.5);
  s.box.size_lwh = Eigen::Vector3d(0.6, 0.6, 1.8);
  one.states = {s};
  const Track one_out = boxes::smoothTrack(one);
  ASSERT_EQ(one_out.states.size(), 1u);
  EXPECT_EQ(one_out.states[0].box.centre, s.box.centre);
  EXPECT_EQ(one_out.states[0].box.yaw, s.box.yaw);
  EXPECT_EQ(one_out.states[0].box.velocity_xy, s.box.velocity_xy);
  EXPECT_EQ(one_out.states[0].box.track_id, 3);
  EXPECT_EQ(one_out.states[0].box.label, 30);

  // Two and three states at constant velocity (one yaw flipped by pi): the line through them.
  const Eigen::Vector3d v(1.2, -0.4, 0.0);
  for (const int n : {2, 3}) {
    Track t = one;
    t.states.clear();
    for (int k = 0; k < n; ++k) {
      TrackState q = s;
      q.frame = 4 + k;
      q.time_s = 0.4 + 0.1 * k;
      q.box.centre = s.box.centre + v * 0.1 * k;
      q.box.yaw = std::atan2(v.y(), v.x()) + (k == 1 ? kPi : 0);
      t.states.push_back(q);
    }
    const Track out = boxes::smoothTrack(t);
    ASSERT_EQ(out.states.size(), static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const core::Box3& b = out.states[k].box;
      EXPECT_LT((b.centre - t.states[k].box.centre).norm(), 1e-6) << n << " states";
      EXPECT_LT((b.velocity_xy - v.head<2>()).norm(), 1e-6) << n << " states";
      EXPECT_LT(angleError(b.yaw, std::atan2(v.y(), v.x()), 2 * kPi), 1e-6) << n << " states";
    }
  }
}

TEST(TrackSmoothing, UnmeasuredStatesAreBridged) {
  // Predicted states in a gap carry wrong boxes; with weight 0 the splines bridge the gap.
  std::mt19937 rng(13);
  const Motion m{{0, 0}, 0.2, 6.0, 0.1};
  Track t = noisyTrack(m, 50, 0.0, rng);
  for (int k = 20; k < 26; ++k) {
    t.states[k].measured = false;
    t.states[k].box.centre += Eigen::Vector3d(3, -3, 0);
    t.states[k].box.yaw += 1.0;
  }
  const Track out = boxes::smoothTrack(t);
  for (int k = 20; k < 26; ++k) {
    const double time = t.states[k].time_s;
    EXPECT_FALSE(out.states[k].measured);
    EXPECT_LT((out.states[k].box.centre.head<2>() - m.at(time)).norm(), 0.3) << "frame " << k;
    EXPECT_LT(angleError(out.states[k].box.yaw, m.heading(time), 2 * kPi), 5 * kPi / 180);
  }
}

TEST(TrackSmoothing, BoxesPerFrame) {
  std::mt19937 rng(14);
  Track a = noisyTrack({{0, 0}, 0.0, 5.0, 0.0}, 10, 0.0, rng);  // frames 3..12
  Track b = noisyTrack({{0, 9}, 1.0, 5.0, 0.0}, 4, 0.0, rng);   // frames 3..6
  a.id = 1;
  b.id = 2;
  b.label = 30;
  const auto frames = boxes::boxesPerFrame({a, b}, 10);
  ASSERT_EQ(frames.size(), 10u);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::size_t expected = k < 3 ? 0 : k <= 6 ? 2 : 1;
    ASSERT_EQ(frames[k].size(), expected) << "frame " << k;
    for (std::size_t i = 0; i < frames[k].size(); ++i) {
      EXPECT_EQ(frames[k][i].track_id, static_cast<int>(i) + 1);
      EXPECT_EQ(frames[k][i].label, i == 0 ? 10 : 30);
      EXPECT_TRUE(frames[k][i].moving);
      const Track& src = i == 0 ? a : b;
      EXPECT_EQ(frames[k][i].centre, src.states[k - 3].box.centre);
    }
  }
}
