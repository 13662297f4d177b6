#include "unilips/outputs/boxes/track_smoothing.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace unilips::boxes {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform cubic B-spline on [t0, t0 + segments * h]; control points (segments + 3) x channels.
struct UniformCubicSpline {
  double t0 = 0, h = 1;
  int segments = 1;
  Eigen::MatrixXd control;
};

// Segment of t (clamped to the span) and the local parameter u in [0, 1].
int segmentOf(const UniformCubicSpline& s, double t, double& u) {
  const double x = (t - s.t0) / s.h;
  const int k = std::clamp(static_cast<int>(std::floor(x)), 0, s.segments - 1);
  u = x - k;
  return k;
}

Eigen::Vector4d basis(double u) {
  const double u2 = u * u, u3 = u2 * u, v = 1 - u;
  return Eigen::Vector4d(v * v * v, 3 * u3 - 6 * u2 + 4, -3 * u3 + 3 * u2 + 3 * u + 1, u3) / 6;
}

Eigen::Vector4d basisDerivative(double u) {  // d/du
  const double v = 1 - u;
  return Eigen::Vector4d(-v * v, 3 * u * u - 4 * u, -3 * u * u + 2 * u + 1, u * u) / 2;
}

Eigen::VectorXd valueAt(const UniformCubicSpline& s, double t) {
  double u = 0;
  const int k = segmentOf(s, t, u);
  return s.control.middleRows<4>(k).transpose() * basis(u);
}

Eigen::VectorXd derivativeAt(const UniformCubicSpline& s, double t) {
  double u = 0;
  const int k = segmentOf(s, t, u);
  return s.control.middleRows<4>(k).transpose() * basisDerivative(u) / s.h;
}

// Knots over the span of the times: equal segments no longer than knot_spacing_s.
UniformCubicSpline knotsFor(const std::vector<double>& times, double knot_spacing_s) {
  UniformCubicSpline s;
  const double span = times.back() - times.front();
  s.t0 = times.front();
  s.segments = std::max(1, static_cast<int>(std::ceil(span / knot_spacing_s - 1e-9)));
  s.h = span > 0 ? span / s.segments : 1.0;
  return s;
}

// Least squares of sum_j w_j (f(t_j) - y_j)^2 / sigma^2 + sum (second difference)^2 / (psd h^3)
// (the discretised integral of f''^2 / psd, §3.4 e_position / e_yaw plus smoothness). The data
// are centred first so that the tiny ridge against round-off does not pull the fit to zero.
void fitControlPoints(UniformCubicSpline& s, const std::vector<double>& times,
                      const Eigen::VectorXd& weights, const Eigen::MatrixXd& data, double sigma,
                      double psd) {
  const int n_control = s.segments + 3;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(n_control, n_control);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n_control, data.cols());
  const Eigen::RowVectorXd mean = (weights.transpose() * data) / weights.sum();
  for (std::size_t j = 0; j < times.size(); ++j) {
    if (weights(j) <= 0) continue;
    double u = 0;
    const int k = segmentOf(s, times[j], u);
    const Eigen::Vector4d b = basis(u);
    const double w = weights(j) / (sigma * sigma);
    normal.block<4, 4>(k, k) += w * b * b.transpose();
    rhs.middleRows<4>(k) += w * b * (data.row(j) - mean);
  }
  const double smooth = 1.0 / (psd * s.h * s.h * s.h);
  const Eigen::Vector3d d(1, -2, 1);
  for (int k = 0; k + 2 < n_control; ++k) normal.block<3, 3>(k, k) += smooth * d * d.transpose();
  normal.diagonal().array() += 1e-12 * normal.diagonal().maxCoeff();
  s.control = normal.ldlt().solve(rhs);
  s.control.rowwise() += mean;
}

// What the splines fit for a state: its matched detection (the paper's measured x_j, y_j,
// psi_j) where it holds one and fit_detections is on, else its box.
const core::Box3& dataBox(const TrackState& s, const SmoothingConfig& c) {
  return c.fit_detections && s.measured && s.detection ? *s.detection : s.box;
}

// The yaws made continuous modulo pi, then turned as a whole to the heading (track_smoothing.hpp).
// A detection's yaw is first taken modulo pi next to its state's (the tracker's heading).
std::vector<double> consistentHeadings(const Track& track, const Eigen::VectorXd& weights,
                                       const std::vector<Eigen::Vector2d>& velocity,
                                       const SmoothingConfig& c) {
  std::vector<double> yaw(track.states.size());
  for (std::size_t j = 0; j < yaw.size(); ++j) {
    const double state_yaw = track.states[j].box.yaw;
    const double measured =
        state_yaw + std::remainder(dataBox(track.states[j], c).yaw - state_yaw, kPi);
    yaw[j] = j == 0 ? measured : yaw[j - 1] + std::remainder(measured - yaw[j - 1], kPi);
  }
  double along_velocity = 0, along_input = 0;
  bool moving = false;
  for (std::size_t j = 0; j < yaw.size(); ++j) {
    if (weights(j) <= 0) continue;
    along_input += std::cos(yaw[j] - track.states[j].box.yaw) > 0 ? 1 : -1;
    if (velocity[j].norm() < c.heading_min_speed_mps) continue;
    moving = true;
    along_velocity += std::cos(yaw[j] - std::atan2(velocity[j].y(), velocity[j].x()));
  }
  if ((moving ? along_velocity : along_input) < 0)
    for (double& y : yaw) y += kPi;
  return yaw;
}

Eigen::Vector3d sizeQuantile(const Track& track, const SmoothingConfig& c) {
  Eigen::Vector3d out = track.states.front().box.size_lwh;
  std::vector<double> values;
  for (int d = 0; d < 3; ++d) {
    values.clear();
    for (const TrackState& s : track.states)
      if (s.measured) values.push_back(dataBox(s, c).size_lwh(d));
    if (values.empty()) continue;
    const auto rank = static_cast<std::ptrdiff_t>(std::lround(
        std::clamp(c.size_quantile, 0.0, 1.0) * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + rank, values.end());
    out(d) = values[static_cast<std::size_t>(rank)];
  }
  return out;
}

}  // namespace

Track smoothTrack(const Track& track, const SmoothingConfig& config) {
  Track out = track;
  const std::size_t n = track.states.size();
  if (n == 0) return out;
  const Eigen::Vector3d size = sizeQuantile(track, config);
  for (TrackState& s : out.states) {
    s.box.size_lwh = size;
    s.box.label = track.label;
    s.box.track_id = track.id;
  }
  std::vector<double> times(n);
  Eigen::VectorXd weights(n);
  int n_measured = 0;
  for (std::size_t j = 0; j < n; ++j) {
    times[j] = track.states[j].time_s;
    weights(j) = track.states[j].measured ? 1.0 : std::max(0.0, config.unmeasured_weight);
    n_measured += track.states[j].measured ? 1 : 0;
  }
  if (n_measured < 2) weights.setOnes();  // too few detections: fit what the track holds
  if (n < 2 || !(times.back() > times.front())) return out;

  UniformCubicSpline position = knotsFor(times, config.knot_spacing_s);
  Eigen::MatrixXd centres(n, 3);
  for (std::size_t j = 0; j < n; ++j)
    centres.row(j) = dataBox(track.states[j], config).centre.transpose();
  fitControlPoints(position, times, weights, centres, config.position_sigma_m,
                   config.position_acceleration_psd);
  std::vector<Eigen::Vector2d> velocity(n);
  for (std::size_t j = 0; j < n; ++j) velocity[j] = derivativeAt(position, times[j]).head<2>();

  const std::vector<double> yaw = consistentHeadings(track, weights, velocity, config);
  UniformCubicSpline heading = position;
  Eigen::MatrixXd cos_sin(n, 2);
  for (std::size_t j = 0; j < n; ++j) cos_sin.row(j) << std::cos(yaw[j]), std::sin(yaw[j]);
  fitControlPoints(heading, times, weights, cos_sin, config.yaw_sigma, config.yaw_acceleration_psd);

  for (std::size_t j = 0; j < n; ++j) {
    core::Box3& box = out.states[j].box;
    box.centre = valueAt(position, times[j]);
    box.velocity_xy = velocity[j];
    const Eigen::Vector2d f = valueAt(heading, times[j]);
    box.yaw = std::atan2(f.y(), f.x());
  }
  return out;
}

std::vector<Track> smoothTracks(const std::vector<Track>& tracks, const SmoothingConfig& config) {
  std::vector<Track> out;
  out.reserve(tracks.size());
  for (const Track& t : tracks) out.push_back(smoothTrack(t, config));
  return out;
}

std::vector<std::vector<core::Box3>> boxesPerFrame(const std::vector<Track>& tracks,
                                                   std::size_t num_frames) {
  std::vector<std::vector<core::Box3>> frames(num_frames);
  for (const Track& t : tracks)
    for (const TrackState& s : t.states) {
      if (s.frame < 0 || static_cast<std::size_t>(s.frame) >= num_frames) continue;
      core::Box3 box = s.box;
      box.track_id = t.id;
      box.label = t.label;
      box.moving = true;
      frames[static_cast<std::size_t>(s.frame)].push_back(box);
    }
  return frames;
}

}  // namespace unilips::boxes
