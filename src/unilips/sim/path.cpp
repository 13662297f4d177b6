#include "unilips/sim/path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "unilips/core/se3.hpp"

namespace unilips::sim {
namespace {

Eigen::Vector2d dir(double heading) {
  return {std::cos(heading), std::sin(heading)};
}

double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

}  // namespace

void Path::add(const Eigen::Vector2d& start, double heading, double curvature, double length) {
  if (length <= 1e-9) return;
  segments_.push_back({start, heading, curvature, length, length_});
  length_ += length;
}

Path Path::line(const Eigen::Vector2d& start, double heading, double length_m) {
  Path p;
  p.add(start, heading, 0, length_m);
  return p;
}

Path Path::fromCorners(const std::vector<Eigen::Vector2d>& corners, double turn_radius_m,
                       bool closed) {
  const std::size_t n = corners.size();
  if (n < 2) throw std::invalid_argument("Path needs at least two corners");
  Path p;
  p.closed_ = closed;
  // Tangent points: each rounded corner c with incoming u and outgoing w directions is replaced
  // by an arc from c - u d to c + w d, d = R tan(turn / 2).
  auto cornerOf = [&](std::size_t i) { return corners[(i + n) % n]; };
  std::vector<Eigen::Vector2d> arc_in(n), arc_out(n);
  std::vector<double> turn(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    arc_in[i] = arc_out[i] = corners[i];
    const bool interior = closed || (i > 0 && i + 1 < n);
    if (!interior) continue;
    const Eigen::Vector2d u = (cornerOf(i) - cornerOf(i - 1)).normalized();
    const Eigen::Vector2d w = (cornerOf(i + 1) - cornerOf(i)).normalized();
    turn[i] = wrapAngle(std::atan2(w.y(), w.x()) - std::atan2(u.y(), u.x()));
    const double d = turn_radius_m * std::tan(std::abs(turn[i]) / 2);
    arc_in[i] = corners[i] - u * d;
    arc_out[i] = corners[i] + w * d;
  }
  const std::size_t legs = closed ? n : n - 1;
  for (std::size_t i = 0; i < legs; ++i) {
    const std::size_t j = (i + 1) % n;
    const Eigen::Vector2d a = arc_out[i], b = arc_in[j];
    const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
    p.add(a, heading, 0, (b - a).norm());
    const bool interior = closed || (j > 0 && j + 1 < n);
    if (interior && std::abs(turn[j]) > 1e-9) {
      const double k = (turn[j] > 0 ? 1.0 : -1.0) / turn_radius_m;
      p.add(b, heading, k, std::abs(turn[j]) * turn_radius_m);
    }
  }
  return p;
}

const Path::Segment& Path::segmentAt(double& s) const {
  if (closed_) s = std::fmod(std::fmod(s, length_) + length_, length_);
  s = std::clamp(s, 0.0, length_);
  std::size_t i = 0;
  while (i + 1 < segments_.size() && segments_[i + 1].s0 <= s) ++i;
  return segments_[i];
}

double Path::curvatureAt(double s) const {
  return segmentAt(s).curvature;
}

PathPoint Path::at(double s) const {
  const Segment& g = segmentAt(s);
  const double ds = s - g.s0;
  if (std::abs(g.curvature) < 1e-12) return {g.start + dir(g.heading0) * ds, g.heading0};
  // Arc: centre to the left (k > 0) or right (k < 0) of the start heading.
  const double r = 1.0 / g.curvature;
  const Eigen::Vector2d centre =
      g.start + r * Eigen::Vector2d(-std::sin(g.heading0), std::cos(g.heading0));
  const double h = g.heading0 + g.curvature * ds;
  return {centre + r * Eigen::Vector2d(std::sin(h), -std::cos(h)), h};
}

void Trajectory::planSpeed(double t_end) {
  // Speed limit along the path on a 0.5 m grid, then acceleration and braking limits by a
  // forward and a backward pass (v^2 changes by at most 2 a ds per step).
  constexpr double ds = 0.5;
  const double s_end = s0_m + speed_m_s * t_end + 50.0;
  const int n = static_cast<int>((s_end - s0_m) / ds) + 2;
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) {
    const double k = std::abs(path.curvatureAt(s0_m + i * ds));
    v[i] = k > 1e-9 ? std::min(speed_m_s, std::sqrt(max_lateral_accel_m_s2 / k)) : speed_m_s;
  }
  // Curvature steps where a curve starts: look half a car length ahead as well.
  for (int i = 0; i + 1 < n; ++i) v[i] = std::min(v[i], v[i + 1]);
  for (int i = 0; i + 1 < n; ++i)
    v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2 * max_accel_m_s2 * ds));
  for (int i = n - 2; i >= 0; --i)
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2 * max_decel_m_s2 * ds));
  auto speedAt = [&](double s) {
    const double x = std::clamp((s - s0_m) / ds, 0.0, n - 1.001);
    const int i = static_cast<int>(x);
    return v[i] + (x - i) * (v[i + 1] - v[i]);
  };
  plan_s_.clear();
  plan_v_.clear();
  double s = s0_m;
  for (double t = 0; t <= t_end + kPlanDt; t += kPlanDt) {
    plan_s_.push_back(s);
    plan_v_.push_back(speedAt(s));
    const double mid = s + 0.5 * kPlanDt * speedAt(s);  // midpoint step
    s += kPlanDt * speedAt(mid);
  }
}

double Trajectory::arcLength(double t) const {
  if (!plan_s_.empty()) {
    // Cubic Hermite between planned samples: continuous position and speed.
    const double x = std::clamp(t / kPlanDt, 0.0, static_cast<double>(plan_s_.size()) - 1.001);
    const std::size_t k = static_cast<std::size_t>(x);
    const double u = x - k, u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * plan_s_[k] + (u3 - 2 * u2 + u) * kPlanDt * plan_v_[k] +
           (-2 * u3 + 3 * u2) * plan_s_[k + 1] + (u3 - u2) * kPlanDt * plan_v_[k + 1];
  }
  const double w = 2 * M_PI / wave_period_s;
  // Integral of speed + wave * sin(w t), zero at t = 0.
  return s0_m + speed_m_s * t + speed_wave_m_s * (1 - std::cos(w * t)) / w;
}

Eigen::Isometry3d Trajectory::pose(double t) const {
  const PathPoint p = path.at(arcLength(t));
  const double w = 2 * M_PI / sway_period_s;
  const double roll = sway_rad * std::sin(w * t), pitch = 0.5 * sway_rad * std::sin(0.7 * w * t);
  return core::fromRollPitchYaw(roll, pitch, p.heading, Eigen::Vector3d(p.xy.x(), p.xy.y(), z_m));
}

Motion Trajectory::motion(double t) const {
  // Central differences; pose(t) is smooth within a segment, h keeps errors below 1e-6.
  constexpr double h = 1e-3;
  const Eigen::Isometry3d a = pose(t - h), b = pose(t), c = pose(t + h);
  Motion m;
  m.velocity_world = (c.translation() - a.translation()) / (2 * h);
  m.accel_world = (c.translation() - 2 * b.translation() + a.translation()) / (h * h);
  m.omega_body = core::logSO3(a.rotation().transpose() * c.rotation()) / (2 * h);
  return m;
}

}  // namespace unilips::sim
