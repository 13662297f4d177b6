#include "unilips/odometry/deskew.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "unilips/core/se3.hpp"

namespace unilips::odometry {
namespace {

// One interval of the motion table: the transform at its start (R row-major, then t) and its
// change to the next sample, so a point's transform is base + w * slope, w in [0, 1].
struct Interval {
  double base[12], slope[12];
};

// The exact motion exp(s xi) sampled at s_lo + k h, k = 0..intervals, as intervals.
std::vector<Interval> motionTable(const core::Vector6d& xi, double s_lo, double h, int intervals) {
  std::vector<Interval> table(static_cast<std::size_t>(intervals));
  const auto flat = [&](double s, double* v) {
    const Eigen::Isometry3d T = core::expSE3(s * xi);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) v[3 * r + c] = T.linear()(r, c);
      v[9 + r] = T.translation()(r);
    }
  };
  double next[12];
  flat(s_lo, next);
  for (int k = 0; k < intervals; ++k) {
    Interval& in = table[static_cast<std::size_t>(k)];
    std::copy(next, next + 12, in.base);
    flat(s_lo + (k + 1) * h, next);
    for (int j = 0; j < 12; ++j) in.slope[j] = next[j] - in.base[j];
  }
  return table;
}

}  // namespace

std::vector<Eigen::Vector3f> deskew(const core::PointCloud& cloud, const Eigen::Isometry3d& delta,
                                    double period_s, double t_ref_s) {
  std::vector<Eigen::Vector3f> out(cloud.xyz);
  if (!cloud.hasTime() || period_s <= 0) return out;
  const core::Vector6d xi = core::logSE3(delta);
  // The sweep fraction s of each point: (t - t_ref) / period. Its finite range sets the table.
  float t_lo = std::numeric_limits<float>::infinity(), t_hi = -t_lo;
  for (float t : cloud.time_s)
    if (std::isfinite(t)) t_lo = std::min(t_lo, t), t_hi = std::max(t_hi, t);
  const double s_lo = (t_lo - t_ref_s) / period_s, s_hi = (t_hi - t_ref_s) / period_s;
  // Samples close enough that the straight line between two differs from the motion by a
  // rounding error. The rotation turns by at most kMaxTurn between samples: the chord's error is
  // under kMaxTurn^2 / 8 = 5e-9 of the range (0.5 um at 100 m, below a float's spacing there).
  // The translation V(s phi) s rho bends by |phi| |rho| e^(|s| |phi|) at most (its second
  // derivative in s): the chord's error h^2 / 8 of that is held under kMaxBend. Times spread
  // over more than a few sweeps, a sweep needing more than kMaxIntervals, or no finite time:
  // each point's exponential is evaluated exactly.
  constexpr double kMaxTurn = 2e-4;  // rad between samples
  constexpr double kMaxBend = 1e-7;  // m
  constexpr double kMaxIntervals = 16384;
  const double span = s_hi - s_lo, phi = xi.tail<3>().norm();
  const double bend = phi * xi.head<3>().norm() * std::exp(std::max(-s_lo, s_hi) * phi);
  const double needed = std::max(phi * span / kMaxTurn, span * std::sqrt(bend / (8 * kMaxBend)));
  const bool tabled = span >= 0 && span <= 4.0 && needed < kMaxIntervals;
  const int intervals = tabled ? std::max(1, static_cast<int>(std::ceil(needed))) : 0;
  const double h = intervals > 0 && span > 0 ? span / intervals : 1.0;
  const std::vector<Interval> table =
      tabled ? motionTable(xi, s_lo, h, intervals) : std::vector<Interval>{};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 4096), [&](const auto& r) {
    // The points of one firing (a column of the sweep) share their time stamp and come one
    // after the other: the transform of the last time is kept and reused. The transform is a
    // function of the time alone, so the result does not depend on the chunking.
    double t_last = 0;
    double T[12] = {};
    bool have_last = false;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const double t = cloud.time_s[i];
      if (!have_last || t != t_last) {
        const double s = (t - t_ref_s) / period_s;
        if (tabled && std::isfinite(t)) {
          const double u = (s - s_lo) / h;
          const int k = std::clamp(static_cast<int>(u), 0, intervals - 1);
          const double w = u - k;
          const Interval& in = table[static_cast<std::size_t>(k)];
          for (int j = 0; j < 12; ++j) T[j] = in.base[j] + w * in.slope[j];
        } else {
          const Eigen::Isometry3d E = core::expSE3(s * xi);
          for (int a = 0; a < 3; ++a) {
            for (int c = 0; c < 3; ++c) T[3 * a + c] = E.linear()(a, c);
            T[9 + a] = E.translation()(a);
          }
        }
        t_last = t;
        have_last = true;
      }
      const Eigen::Vector3d p = cloud.xyz[i].cast<double>();
      out[i] =
          Eigen::Vector3f(static_cast<float>(T[0] * p.x() + T[1] * p.y() + T[2] * p.z() + T[9]),
                          static_cast<float>(T[3] * p.x() + T[4] * p.y() + T[5] * p.z() + T[10]),
                          static_cast<float>(T[6] * p.x() + T[7] * p.y() + T[8] * p.z() + T[11]));
    }
  });
  return out;
}

bool gyroRotation(const std::vector<core::ImuSample>& imu, double t_start_s, double period_s,
                  const Eigen::Matrix3d& R_lidar_imu, Eigen::Matrix3d& R_delta) {
  const double t_end = t_start_s + period_s;
  if (imu.size() < 2 || imu.front().t > t_start_s || imu.back().t < t_end) return false;
  auto it = std::upper_bound(imu.begin(), imu.end(), t_start_s,
                             [](double t, const core::ImuSample& s) { return t < s.t; });
  if (it != imu.begin()) --it;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // IMU frame at t_start -> now
  for (; it + 1 != imu.end() && it->t < t_end; ++it) {
    const double a = std::max(it->t, t_start_s), b = std::min((it + 1)->t, t_end);
    if (b <= a) continue;
    R = R * core::expSO3(0.5 * (it->gyro_rad_s + (it + 1)->gyro_rad_s) * (b - a));
  }
  R_delta = R_lidar_imu * R * R_lidar_imu.transpose();
  return true;
}

}  // namespace unilips::odometry
