#include "unilips/eval/odometry.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace unilips::eval {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Rotation angle of R in rad, devkit formula acos(clamp((trace − 1) / 2, −1, 1)) (segment errors
// use it as METRICS.md prescribes).
double rotationAngle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0));
}

// Rotation angle of R in rad from atan2(‖axis part‖, cos part): accurate near 0 too, where acos
// of the trace resolves only ~1e-8 rad. Used for the RMSE, which METRICS.md leaves open.
double rotationAngleRobust(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * w.norm(), 0.5 * (R.trace() - 1.0));
}

// Cumulative ground-truth path length per frame, m (dist[0] = 0).
std::vector<double> pathDistances(const std::vector<Eigen::Isometry3d>& gt) {
  std::vector<double> dist(gt.size(), 0.0);
  for (size_t i = 1; i < gt.size(); ++i)
    dist[i] = dist[i - 1] + (gt[i].translation() - gt[i - 1].translation()).norm();
  return dist;
}

// The lengths to evaluate, ascending and unique, with the short-log rule of OdometryEvalConfig.
std::vector<double> evaluatedLengths(const OdometryEvalConfig& cfg, double path_length) {
  std::vector<double> lengths = cfg.lengths_m;
  std::sort(lengths.begin(), lengths.end());
  lengths.erase(std::unique(lengths.begin(), lengths.end()), lengths.end());
  const bool nothing_fits = lengths.empty() || path_length <= lengths.front();
  if (cfg.add_short_lengths && nothing_fits) {
    for (double l : {10.0, 20.0, 50.0})
      if (!std::binary_search(lengths.begin(), lengths.end(), l))
        lengths.insert(std::lower_bound(lengths.begin(), lengths.end(), l), l);
  }
  return lengths;
}

}  // namespace

Eigen::Isometry3d alignSE3(const std::vector<Eigen::Vector3d>& src,
                           const std::vector<Eigen::Vector3d>& dst) {
  if (src.size() != dst.size())
    throw std::invalid_argument("alignSE3: " + std::to_string(src.size()) + " source points for " +
                                std::to_string(dst.size()) + " target points");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (src.empty()) return T;
  const double n = static_cast<double>(src.size());
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    mu_s += src[i];
    mu_d += dst[i];
  }
  mu_s /= n;
  mu_d /= n;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // sum (s − mu_s)(d − mu_d)^T
  for (size_t i = 0; i < src.size(); ++i) H += (src[i] - mu_s) * (dst[i] - mu_d).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  // Reflection fix: flip the axis of the smallest singular value when V U^T has det −1.
  Eigen::Vector3d d(1.0, 1.0, (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  const Eigen::Matrix3d R = V * d.asDiagonal() * U.transpose();
  T.linear() = R;
  T.translation() = mu_d - R * mu_s;
  return T;
}

OdometryErrors evaluateOdometry(const std::vector<Eigen::Isometry3d>& estimate,
                                const std::vector<Eigen::Isometry3d>& ground_truth,
                                const OdometryEvalConfig& config) {
  if (estimate.size() != ground_truth.size())
    throw std::invalid_argument("evaluateOdometry: " + std::to_string(estimate.size()) +
                                " estimated poses for " + std::to_string(ground_truth.size()) +
                                " ground-truth poses");
  if (config.step_frames < 1)
    throw std::invalid_argument("evaluateOdometry: step_frames must be >= 1, got " +
                                std::to_string(config.step_frames));
  OdometryErrors out;
  const size_t n = ground_truth.size();
  if (n == 0) return out;

  const std::vector<double> dist = pathDistances(ground_truth);
  out.path_length_m = dist.back();

  // Relative segment errors.
  double t_sum_all = 0.0, r_sum_all = 0.0;
  for (double len : evaluatedLengths(config, out.path_length_m)) {
    if (!(len > 0.0)) continue;
    SegmentError seg{len, 0.0, 0.0, 0};
    double t_sum = 0.0, r_sum = 0.0;
    for (size_t i = 0; i < n; i += static_cast<size_t>(config.step_frames)) {
      // First j with dist[j] > dist[i] + len (dist is non-decreasing).
      const auto it = std::upper_bound(dist.begin() + static_cast<std::ptrdiff_t>(i), dist.end(),
                                       dist[i] + len);
      if (it == dist.end()) break;  // later starts have even less path ahead
      const size_t j = static_cast<size_t>(it - dist.begin());
      const Eigen::Isometry3d dP = estimate[i].inverse() * estimate[j];
      const Eigen::Isometry3d dG = ground_truth[i].inverse() * ground_truth[j];
      const Eigen::Isometry3d E = dP.inverse() * dG;
      const double t_err = E.translation().norm() / len;
      const double r_err = rotationAngle(E.linear()) / len;
      t_sum += t_err;
      r_sum += r_err;
      ++seg.count;
    }
    if (seg.count == 0) continue;
    seg.t_err_pct = 100.0 * t_sum / seg.count;
    seg.r_err_deg_per_m = kRadToDeg * r_sum / seg.count;
    t_sum_all += t_sum;
    r_sum_all += r_sum;
    out.segments += seg.count;
    out.per_length.push_back(seg);
  }
  if (out.segments > 0) {
    out.t_rel_pct = 100.0 * t_sum_all / out.segments;
    out.r_rel_deg_per_m = kRadToDeg * r_sum_all / out.segments;
  }

  // ATE after SE(3) alignment of the estimate positions onto the ground-truth positions, and the
  // unaligned rotation RMSE.
  std::vector<Eigen::Vector3d> p(n), g(n);
  for (size_t i = 0; i < n; ++i) {
    p[i] = estimate[i].translation();
    g[i] = ground_truth[i].translation();
  }
  const Eigen::Isometry3d A = alignSE3(p, g);
  double pos_sq = 0.0, rot_sq = 0.0;
  for (size_t i = 0; i < n; ++i) {
    pos_sq += (A * p[i] - g[i]).squaredNorm();
    const double a = kRadToDeg * rotationAngleRobust(ground_truth[i].linear().transpose() *
                                                     estimate[i].linear());
    rot_sq += a * a;
  }
  out.ate_m = std::sqrt(pos_sq / static_cast<double>(n));
  out.ate_rot_deg_unaligned = std::sqrt(rot_sq / static_cast<double>(n));

  // End-point drift with the first poses made to coincide.
  if (out.path_length_m > 0.0) {
    const Eigen::Isometry3d last =
        ground_truth.front() * estimate.front().inverse() * estimate.back();
    out.final_drift_pct =
        100.0 * (last.translation() - ground_truth.back().translation()).norm() / out.path_length_m;
  }
  return out;
}

}  // namespace unilips::eval
