#include "unilips/outputs/boxes/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "unilips/outputs/boxes/hungarian.hpp"

namespace unilips::boxes {
namespace {

constexpr double kPi = 3.14159265358979323846;
enum StateIndex { kX = 0, kY, kZ, kYaw, kVx, kVy, kYawRate };
using StateVector = Eigen::Matrix<double, 7, 1>;
using StateCovariance = Eigen::Matrix<double, 7, 7>;

double wrapAngle(double a) {
  return std::remainder(a, 2 * kPi);
}  // to [-pi, pi]

// The angle measured + k*pi closest to reference (a cuboid's yaw is ambiguous by pi).
double alignModPi(double measured, double reference) {
  return reference + std::remainder(measured - reference, kPi);
}

struct LiveTrack {
  StateVector x = StateVector::Zero();
  StateCovariance p = StateCovariance::Zero();
  int hits = 0, misses = 0;
  bool heading_resolved = false;
  int birth_frame = 0, birth_index = 0;
  std::vector<TrackState> states;
  std::vector<Eigen::Vector3d> recent_sizes;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::vector<std::pair<uint16_t, int>> label_votes;  // in order of first sighting
  double last_score = 1;
};

bool confirmed(const LiveTrack& t, const TrackerConfig& c) {
  return t.hits >= c.min_hits;
}

LiveTrack startTrack(const core::Box3& det, int frame, int index, const TrackerConfig& c) {
  LiveTrack t;
  t.x << det.centre, det.yaw, 0, 0, 0;
  const double sp = c.position_noise_m, sv = c.initial_speed_sigma_mps;
  t.p.diagonal() << sp * sp, sp * sp, c.height_noise_m * c.height_noise_m,
      c.yaw_noise_rad * c.yaw_noise_rad, sv * sv, sv * sv,
      c.initial_yaw_rate_sigma_radps * c.initial_yaw_rate_sigma_radps;
  t.birth_frame = frame;
  t.birth_index = index;
  return t;
}

// Constant velocity and yaw rate over dt; piecewise constant accelerations as process noise.
void predict(LiveTrack& t, double dt, const TrackerConfig& c) {
  StateCovariance f = StateCovariance::Identity();
  f(kX, kVx) = f(kY, kVy) = f(kYaw, kYawRate) = dt;
  t.x = f * t.x;
  StateCovariance q = StateCovariance::Zero();
  const auto addPair = [&](int pos, int rate, double sigma) {
    const double s2 = sigma * sigma;
    q(pos, pos) = s2 * dt * dt * dt * dt / 4;
    q(pos, rate) = q(rate, pos) = s2 * dt * dt * dt / 2;
    q(rate, rate) = s2 * dt * dt;
  };
  addPair(kX, kVx, c.acceleration_noise_mps2);
  addPair(kY, kVy, c.acceleration_noise_mps2);
  addPair(kYaw, kYawRate, c.yaw_acceleration_noise_radps2);
  q(kZ, kZ) = c.height_rate_noise_mps * c.height_rate_noise_mps * dt * dt;
  t.p = f * t.p * f.transpose() + q;
}

// Kalman update with the detected centre and the pi-aligned detected yaw.
void update(LiveTrack& t, const core::Box3& det, const TrackerConfig& c) {
  Eigen::Vector4d innovation;
  innovation << det.centre - t.x.head<3>(), alignModPi(det.yaw, t.x(kYaw)) - t.x(kYaw);
  Eigen::Matrix4d s = t.p.topLeftCorner<4, 4>();
  s.diagonal() += Eigen::Vector4d(
      c.position_noise_m * c.position_noise_m, c.position_noise_m * c.position_noise_m,
      c.height_noise_m * c.height_noise_m, c.yaw_noise_rad * c.yaw_noise_rad);
  const Eigen::Matrix<double, 7, 4> gain =
      t.p.leftCols<4>() * s.ldlt().solve(Eigen::Matrix4d::Identity());
  t.x += gain * innovation;
  t.x(kYaw) = wrapAngle(t.x(kYaw));
  const StateCovariance p = t.p - gain * t.p.topRows<4>();
  t.p = (p + p.transpose()) / 2;
}

// Per dimension, the q-quantile of the recent sizes (see tracker.hpp).
Eigen::Vector3d robustSize(const std::vector<Eigen::Vector3d>& sizes, double q) {
  Eigen::Vector3d out;
  std::vector<double> values(sizes.size());
  const auto rank = static_cast<std::ptrdiff_t>(
      std::lround(std::clamp(q, 0.0, 1.0) * static_cast<double>(sizes.size() - 1)));
  for (int d = 0; d < 3; ++d) {
    for (std::size_t i = 0; i < sizes.size(); ++i) values[i] = sizes[i](d);
    std::nth_element(values.begin(), values.begin() + rank, values.end());
    out(d) = values[static_cast<std::size_t>(rank)];
  }
  return out;
}

uint16_t majorityLabel(const std::vector<std::pair<uint16_t, int>>& votes) {
  uint16_t best = 0;
  int best_count = 0;
  for (const auto& [label, count] : votes)
    if (count > best_count) best = label, best_count = count;
  return best;
}

void absorbDetection(LiveTrack& t, const core::Box3& det, const TrackerConfig& c) {
  t.recent_sizes.push_back(det.size_lwh);
  if (static_cast<int>(t.recent_sizes.size()) > std::max(1, c.size_window))
    t.recent_sizes.erase(t.recent_sizes.begin());
  t.size = robustSize(t.recent_sizes, c.size_quantile);
  const auto vote = std::find_if(t.label_votes.begin(), t.label_votes.end(),
                                 [&](const auto& v) { return v.first == det.label; });
  if (vote == t.label_votes.end())
    t.label_votes.emplace_back(det.label, 1);
  else
    ++vote->second;
  t.last_score = det.score;
}

// Once a confirmed track moves fast enough, its yaw points along its velocity (tracker.hpp).
void orientAlongVelocity(LiveTrack& t, const TrackerConfig& c) {
  const Eigen::Vector2d v = t.x.segment<2>(kVx);
  if (!confirmed(t, c) || v.norm() < c.heading_min_speed_mps) return;
  const bool against = std::cos(t.x(kYaw) - std::atan2(v.y(), v.x())) < 0;
  if (against) {
    t.x(kYaw) = wrapAngle(t.x(kYaw) + kPi);
    if (!t.heading_resolved)
      for (TrackState& s : t.states) s.box.yaw = wrapAngle(s.box.yaw + kPi);
  }
  t.heading_resolved = true;
}

void recordState(LiveTrack& t, int frame, double time_s, const core::Box3* det) {
  TrackState s;
  s.frame = frame;
  s.time_s = time_s;
  s.measured = det != nullptr;
  if (det) s.detection = *det;
  s.box.centre = t.x.head<3>();
  s.box.yaw = wrapAngle(t.x(kYaw));
  s.box.size_lwh = t.size;
  s.box.velocity_xy = t.x.segment<2>(kVx);
  s.box.label = majorityLabel(t.label_votes);
  s.box.score = t.last_score;
  s.box.num_points = det ? det->num_points : 0;
  t.states.push_back(s);
}

// Bird's-eye gate of a track for a frame dt after its last one (see TrackerConfig).
double gateOf(const LiveTrack& t, double dt, const TrackerConfig& c) {
  if (t.hits <= 1) return c.gate_m + c.max_birth_speed_mps * dt;
  return c.gate_m + c.gate_per_speed_s * t.x.segment<2>(kVx).norm();
}

Track finishTrack(LiveTrack& t) {
  Track out;
  while (!t.states.empty() && !t.states.back().measured) t.states.pop_back();
  out.label = majorityLabel(t.label_votes);
  out.states = std::move(t.states);
  for (TrackState& s : out.states) s.box.label = out.label;
  return out;
}

void checkInputs(const std::vector<std::vector<core::Box3>>& detections,
                 const std::vector<double>& times) {
  if (detections.size() != times.size())
    throw std::invalid_argument("trackBoxes: detections and frame_times_s differ in size");
  for (std::size_t k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1]))
      throw std::invalid_argument("trackBoxes: frame_times_s must increase strictly");
}

}  // namespace

std::vector<Track> trackBoxes(const std::vector<std::vector<core::Box3>>& detections,
                              const std::vector<double>& frame_times_s,
                              const TrackerConfig& config) {
  checkInputs(detections, frame_times_s);
  std::vector<LiveTrack> live;
  std::vector<std::pair<std::pair<int, int>, Track>> done;  // (birth frame, index), track
  const auto retire = [&](LiveTrack& t) {
    if (confirmed(t, config)) done.push_back({{t.birth_frame, t.birth_index}, finishTrack(t)});
  };
  for (std::size_t k = 0; k < detections.size(); ++k) {
    const int frame = static_cast<int>(k);
    const double time_s = frame_times_s[k];
    const double dt = k == 0 ? 0.0 : time_s - frame_times_s[k - 1];
    const std::vector<core::Box3>& dets = detections[k];
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(live.size()),
                         static_cast<Eigen::Index>(dets.size()));
    for (std::size_t i = 0; i < live.size(); ++i) {
      predict(live[i], dt, config);
      const double gate = gateOf(live[i], dt, config);
      for (std::size_t j = 0; j < dets.size(); ++j) {
        const double d = (dets[j].centre.head<2>() - live[i].x.head<2>()).norm();
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            d <= gate ? d : std::numeric_limits<double>::infinity();
      }
    }
    const std::vector<int> match = solveAssignment(cost, std::numeric_limits<double>::max());
    std::vector<char> detection_used(dets.size(), 0);
    std::vector<LiveTrack> survivors;
    survivors.reserve(live.size() + dets.size());
    for (std::size_t i = 0; i < live.size(); ++i) {
      LiveTrack& t = live[i];
      if (match[i] >= 0) {
        const core::Box3& det = dets[static_cast<std::size_t>(match[i])];
        detection_used[static_cast<std::size_t>(match[i])] = 1;
        update(t, det, config);
        absorbDetection(t, det, config);
        ++t.hits;
        t.misses = 0;
        orientAlongVelocity(t, config);
        recordState(t, frame, time_s, &det);
      } else {
        ++t.misses;
        // Tentative tracks end at their first miss, confirmed ones after max_misses.
        if (!confirmed(t, config) || t.misses > config.max_misses) {
          retire(t);
          continue;
        }
        recordState(t, frame, time_s, nullptr);
      }
      survivors.push_back(std::move(t));
    }
    for (std::size_t j = 0; j < dets.size(); ++j) {
      if (detection_used[j]) continue;
      LiveTrack t = startTrack(dets[j], frame, static_cast<int>(j), config);
      absorbDetection(t, dets[j], config);
      t.hits = 1;
      recordState(t, frame, time_s, &dets[j]);
      survivors.push_back(std::move(t));
    }
    live = std::move(survivors);
  }
  for (LiveTrack& t : live) retire(t);
  std::sort(done.begin(), done.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Track> tracks;
  tracks.reserve(done.size());
  for (auto& [birth, track] : done) {
    track.id = static_cast<int>(tracks.size()) + 1;
    for (TrackState& s : track.states) s.box.track_id = track.id;
    tracks.push_back(std::move(track));
  }
  return tracks;
}

}  // namespace unilips::boxes
