// trackBoxes on synthetic world-frame detections with known truth: velocity and heading of a
// noisy constant-velocity object, identities through a crossing, birth and death rules, pi
// flips of the detected yaw, robust size and majority class.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "unilips/outputs/boxes/tracker.hpp"

using namespace unilips;
using boxes::Track;
using boxes::TrackerConfig;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.1;  // s, 10 Hz

double angleError(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * kPi));
}

// A straight constant-velocity object: position at time t.
struct Mover {
  Eigen::Vector2d start, velocity;
  Eigen::Vector2d at(double t) const { return start + velocity * t; }
  double heading() const { return std::atan2(velocity.y(), velocity.x()); }
};

core::Box3 detect(const Mover& m, double t, std::mt19937& rng, double pos_sigma = 0.2,
                  double yaw_sigma = 0.087) {
  std::normal_distribution<double> pos(0, pos_sigma), yaw(0, yaw_sigma);
  core::Box3 b;
  const Eigen::Vector2d c = m.at(t);
  b.centre = Eigen::Vector3d(c.x() + pos(rng), c.y() + pos(rng), 0.8);
  b.yaw = m.heading() + yaw(rng);
  b.size_lwh = Eigen::Vector3d(4.5, 1.9, 1.6);
  b.label = 10;
  b.num_points = 100;
  return b;
}

std::vector<double> frameTimes(int n) {
  std::vector<double> t(n);
  for (int k = 0; k < n; ++k) t[k] = k * kDt;
  return t;
}

}  // namespace

TEST(Tracker, ConstantVelocityObjectGivesOneTrackWithItsVelocity) {
  std::mt19937 rng(1);
  const Mover car{{5, -3}, {10 * std::cos(0.5), 10 * std::sin(0.5)}};
  const int n = 60;
  std::vector<std::vector<core::Box3>> dets(n);
  for (int k = 0; k < n; ++k) dets[k].push_back(detect(car, k * kDt, rng));
  const std::vector<Track> tracks = boxes::trackBoxes(dets, frameTimes(n));
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].id, 1);
  EXPECT_EQ(tracks[0].label, 10);
  ASSERT_EQ(tracks[0].states.size(), static_cast<std::size_t>(n));
  double v_sq = 0, raw_sq = 0, pos_sq = 0, max_v = 0;
  int count = 0;
  for (int k = 10; k < n; ++k) {  // after the filter has settled
    const boxes::TrackState& s = tracks[0].states[k];
    EXPECT_EQ(s.frame, k);
    EXPECT_TRUE(s.measured);
    EXPECT_EQ(s.box.track_id, 1);
    const double v_err = (s.box.velocity_xy - car.velocity).norm();
    max_v = std::max(max_v, v_err);
    v_sq += v_err * v_err;
    pos_sq += (s.box.centre.head<2>() - car.at(k * kDt)).squaredNorm();
    raw_sq += (dets[k][0].centre.head<2>() - car.at(k * kDt)).squaredNorm();
    EXPECT_LT(angleError(s.box.yaw, car.heading()), 10 * kPi / 180) << "frame " << k;
    ++count;
  }
  std::printf("    velocity error RMS %.3f max %.3f m/s; position RMS %.3f m (raw %.3f m)\n",
              std::sqrt(v_sq / count), max_v, std::sqrt(pos_sq / count), std::sqrt(raw_sq / count));
  EXPECT_LT(std::sqrt(v_sq / count), 0.5);  // m/s RMS, speed 10 m/s
  EXPECT_LT(max_v, 1.2);
  EXPECT_LT(pos_sq, raw_sq);  // the filter beats the raw detections
}

TEST(Tracker, CrossingObjectsKeepTheirIds) {
  std::mt19937 rng(2);
  // Both pass through the origin at t = 2.5 s (frame 25), at 60 degrees to each other.
  const Mover a{{-20, 0}, {8, 0}};
  const Eigen::Vector2d vb(8 * std::cos(kPi / 3), 8 * std::sin(kPi / 3));
  const Mover b{-vb * 2.5, vb};
  const int n = 50;
  std::vector<std::vector<core::Box3>> dets(n);
  for (int k = 0; k < n; ++k) {
    if (k >= 3) dets[k].push_back(detect(b, k * kDt, rng));  // b is born later: id 2
    dets[k].push_back(detect(a, k * kDt, rng));
  }
  const std::vector<Track> tracks = boxes::trackBoxes(dets, frameTimes(n));
  ASSERT_EQ(tracks.size(), 2u);
  const Mover* truth[2] = {&a, &b};
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(tracks[i].id, i + 1);
    EXPECT_EQ(tracks[i].states.front().frame, i == 0 ? 0 : 3);
    EXPECT_EQ(tracks[i].states.back().frame, n - 1);
    for (const boxes::TrackState& s : tracks[i].states)
      EXPECT_LT((s.box.centre.head<2>() - truth[i]->at(s.time_s)).norm(), 1.0)
          << "track " << tracks[i].id << " frame " << s.frame;
  }
}

TEST(Tracker, SpuriousShortDetectionsMakeNoTrack) {
  std::mt19937 rng(3);
  const Mover car{{0, 0}, {5, 0}};
  const int n = 30;
  std::vector<std::vector<core::Box3>> dets(n);
  for (int k = 0; k < n; ++k) dets[k].push_back(detect(car, k * kDt, rng));
  core::Box3 ghost = dets[0][0];
  ghost.centre = Eigen::Vector3d(30, 20, 0.5);
  dets[10].push_back(ghost);  // one frame
  ghost.centre = Eigen::Vector3d(-30, 10, 0.5);
  dets[15].push_back(ghost);  // two frames, min_hits is 3
  dets[16].push_back(ghost);
  const std::vector<Track> tracks = boxes::trackBoxes(dets, frameTimes(n));
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].states.size(), static_cast<std::size_t>(n));
}

TEST(Tracker, TrackEndsAfterMaxMissesAndSurvivesShorterGaps) {
  const TrackerConfig config;  // max_misses 5
  const Mover car{{0, 0}, {6, 2}};
  const int n = 50, gap_start = 20;
  for (const int gap : {config.max_misses, config.max_misses + 1}) {
    std::mt19937 rng(4);
    std::vector<std::vector<core::Box3>> dets(n);
    for (int k = 0; k < n; ++k)
      if (k < gap_start || k >= gap_start + gap) dets[k].push_back(detect(car, k * kDt, rng));
    const std::vector<Track> tracks = boxes::trackBoxes(dets, frameTimes(n), config);
    if (gap == config.max_misses) {
      ASSERT_EQ(tracks.size(), 1u) << "gap " << gap;
      ASSERT_EQ(tracks[0].states.size(), static_cast<std::size_t>(n));
      for (int k = gap_start; k < gap_start + gap; ++k) {
        const boxes::TrackState& s = tracks[0].states[k];
        EXPECT_FALSE(s.measured);
        EXPECT_EQ(s.box.num_points, 0);
        EXPECT_LT((s.box.centre.head<2>() - car.at(k * kDt)).norm(), 0.6) << "frame " << k;
      }
    } else {
      ASSERT_EQ(tracks.size(), 2u) << "gap " << gap;
      EXPECT_EQ(tracks[0].states.front().frame, 0);
      EXPECT_EQ(tracks[0].states.back().frame, gap_start - 1);  // trailing predictions cut
      EXPECT_EQ(tracks[1].states.front().frame, gap_start + gap);
      EXPECT_EQ(tracks[1].states.back().frame, n - 1);
      EXPECT_EQ(tracks[1].id, 2);
    }
  }
}

TEST(Tracker, PiFlippedYawsDoNotFlipTheTrack) {
  std::mt19937 rng(5);
  std::bernoulli_distribution flip(0.3);
  const Mover moving{{0, 0}, {-4, 7}};  // heading ~120 degrees
  const Mover parked{{0, 15}, {0, 0}};  // heading 0 by construction (velocity zero)
  const double parked_yaw = 0.4;
  const int n = 60;
  std::vector<std::vector<core::Box3>> dets(n);
  for (int k = 0; k < n; ++k) {
    core::Box3 m = detect(moving, k * kDt, rng);
    if (k < 2 || flip(rng)) m.yaw += kPi;  // the first detections point backwards too
    core::Box3 p = detect(parked, k * kDt, rng);
    p.yaw = parked_yaw + (flip(rng) ? kPi : 0) + std::normal_distribution<double>(0, 0.087)(rng);
    dets[k] = {m, p};
  }
  const std::vector<Track> tracks = boxes::trackBoxes(dets, frameTimes(n));
  ASSERT_EQ(tracks.size(), 2u);
  double max_moving = 0, max_step = 0, max_parked = 0;
  for (const boxes::TrackState& s : tracks[0].states)
    max_moving = std::max(max_moving, angleError(s.box.yaw, moving.heading()));
  const std::vector<boxes::TrackState>& ps = tracks[1].states;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    max_parked = std::max(max_parked, std::abs(std::remainder(ps[k].box.yaw - parked_yaw, kPi)));
    if (k > 0) max_step = std::max(max_step, angleError(ps[k].box.yaw, ps[k - 1].box.yaw));
  }
  std::printf(
      "    max heading error %.2f deg moving, %.2f deg parked (mod pi); max step %.2f deg\n",
      max_moving * 180 / kPi, max_parked * 180 / kPi, max_step * 180 / kPi);
  EXPECT_LT(max_moving, 15 * kPi / 180);  // heading, modulo 2 pi, at every state
  EXPECT_LT(max_parked, 10 * kPi / 180);  // axis of the parked object, modulo pi
  EXPECT_LT(max_step, 20 * kPi / 180);    // and it never turns over
}

TEST(Tracker, RobustSizeAndMajorityClass) {
  std::mt19937 rng(6);
  std::bernoulli_distribution partial(0.4), truck(0.3);
  const Mover car{{0, 0}, {8, 0}};
  const int n = 40;
  std::vector<std::vector<core::Box3>> dets(n);
  for (int k = 0; k < n; ++k) {
    core::Box3 b = detect(car, k * kDt, rng);
    if (partial(rng)) b.size_lwh.x() *= 0.6, b.size_lwh.y() *= 0.7;  // partly seen
    if (truck(rng)) b.label = 18;
    dets[k].push_back(b);
  }
  const std::vector<Track> tracks = boxes::trackBoxes(dets, frameTimes(n));
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].label, 10);
  for (int k = 8; k < n; ++k) {
    const core::Box3& b = tracks[0].states[k].box;
    EXPECT_EQ(b.label, 10);
    EXPECT_NEAR(b.size_lwh.x(), 4.5, 1e-9) << "frame " << k;
    EXPECT_NEAR(b.size_lwh.y(), 1.9, 1e-9) << "frame " << k;
  }
}

TEST(Tracker, RejectsMismatchedOrUnorderedTimes) {
  std::vector<std::vector<core::Box3>> dets(3);
  EXPECT_THROW(boxes::trackBoxes(dets, {0.0, 0.1}), std::invalid_argument);
  EXPECT_THROW(boxes::trackBoxes(dets, {0.0, 0.1, 0.1}), std::invalid_argument);
  EXPECT_TRUE(boxes::trackBoxes(dets, {0.0, 0.1, 0.2}).empty());
}
