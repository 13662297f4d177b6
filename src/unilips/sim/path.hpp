#pragma once
// Planar paths made of straight lines and circular arcs, parameterised by arc length, and the
// trajectories that move along them. A trajectory gives the body pose at any time (x forward,
// y left, z up) and its derivatives, from which the IMU and the motion distortion follow.
#include <Eigen/Geometry>
#include <vector>

namespace unilips::sim {

struct PathPoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // m
  double heading = 0;                            // rad, from +x counter-clockwise
};

class Path {
 public:
  // Polyline through `corners`, each interior corner rounded by an arc of radius turn_radius_m.
  // closed = true joins the last corner back to the first (with rounded corners everywhere).
  static Path fromCorners(const std::vector<Eigen::Vector2d>& corners, double turn_radius_m,
                          bool closed = false);
  static Path line(const Eigen::Vector2d& start, double heading, double length_m);

  double length() const { return length_; }
  bool closed() const { return closed_; }
  // Arc length s is clamped to [0, length] (wrapped for closed paths).
  PathPoint at(double s) const;
  // Signed curvature at s, 1/m (> 0 turning left).
  double curvatureAt(double s) const;

 private:
  struct Segment {
    Eigen::Vector2d start;
    double heading0 = 0;   // rad at the segment start
    double curvature = 0;  // 1/m, 0 for lines, >0 turning left
    double length = 0;     // m
    double s0 = 0;         // arc length at the segment start
  };
  void add(const Eigen::Vector2d& start, double heading, double curvature, double length);
  const struct Segment& segmentAt(double& s) const;
  std::vector<Segment> segments_;
  double length_ = 0;
  bool closed_ = false;
};

struct Motion {
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d accel_world = Eigen::Vector3d::Zero();     // m/s^2, gravity excluded
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();      // rad/s in the body frame
};

// Moves along a path with speed v(t) = speed + speed_wave * sin(2 pi t / wave_period), body at
// height z, with small roll/pitch sway (body roll on a car, gait on a pedestrian).
struct Trajectory {
  Path path;
  double s0_m = 0;            // arc length at t = 0
  double speed_m_s = 10;      // mean speed
  double speed_wave_m_s = 0;  // amplitude of the speed oscillation
  double wave_period_s = 8;
  double z_m = 0;       // body origin height above the ground
  double sway_rad = 0;  // roll/pitch amplitude
  double sway_period_s = 3;
  double t_start_s = 0, t_end_s = 1e9;  // the mover exists in this interval only
  // Drivers slow down for curves: with planSpeed(), the speed is limited so that the lateral
  // acceleration stays below max_lateral_accel, braking and accelerating within the limits
  // (the speed wave is then not used).
  double max_lateral_accel_m_s2 = 3.0;
  double max_decel_m_s2 = 2.0, max_accel_m_s2 = 1.5;

  // Plans the speed profile over [0, t_end_s] (s); without it the speed is speed(t) above.
  void planSpeed(double t_end_s);
  double arcLength(double t) const;
  Eigen::Isometry3d pose(double t) const;  // T_world_body
  Motion motion(double t) const;           // numerical derivatives of pose(t)
  bool activeAt(double t) const { return t >= t_start_s && t <= t_end_s; }

 private:
  static constexpr double kPlanDt = 0.02;  // s, step of the planned profile
  std::vector<double> plan_s_, plan_v_;    // arc length and speed at k * kPlanDt
};

}  // namespace unilips::sim
