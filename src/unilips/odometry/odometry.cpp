#include "unilips/odometry/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "unilips/core/se3.hpp"
#include "unilips/odometry/deskew.hpp"

namespace unilips::odometry {
namespace {

std::vector<Eigen::Vector3f> cropRange(const std::vector<Eigen::Vector3f>& pts, double min_m,
                                       double max_m) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(pts.size());
  const float lo = static_cast<float>(min_m * min_m), hi = static_cast<float>(max_m * max_m);
  for (const auto& p : pts) {
    const float r2 = p.squaredNorm();
    if (r2 >= lo && r2 <= hi) out.push_back(p);
  }
  return out;
}

std::vector<Eigen::Vector3f> transformed(const std::vector<Eigen::Vector3f>& pts,
                                         const Eigen::Isometry3d& T) {
  std::vector<Eigen::Vector3f> out(pts.size());
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = Tf * pts[i];
  return out;
}

}  // namespace

Odometry::Odometry(OdometryConfig config)
    : config_(config), map_(config.voxel_m, config.max_points_per_voxel) {}

void Odometry::setImu(std::vector<core::ImuSample> imu, const Eigen::Isometry3d& T_lidar_imu) {
  imu_ = std::move(imu);
  T_lidar_imu_ = T_lidar_imu;
}

// Adaptive threshold (KISS-ICP style): 3 sigma of the constant-velocity model's error, where an
// error is the translation plus the arc a rotation error sweeps at max range.
double Odometry::threshold() const {
  if (model_error_count_ == 0) return config_.initial_threshold_m;
  return 3.0 * std::sqrt(model_error_sq_sum_ / model_error_count_);
}

Eigen::Isometry3d Odometry::predictedDelta(const FrameInput& frame, bool& used_imu) const {
  used_imu = false;
  const std::size_t n = poses_.size();
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  if (n >= 2) {
    // Constant velocity, rescaled from the last frame interval to one sweep period.
    const Eigen::Isometry3d last = poses_[n - 2].inverse() * poses_[n - 1];
    const double dt = frame_times_[n - 1] - frame_times_[n - 2];
    delta = dt > 1e-6 ? core::interpolate(Eigen::Isometry3d::Identity(), last, frame.period_s / dt)
                      : last;
  }
  Eigen::Matrix3d R;
  if (!imu_.empty() &&
      gyroRotation(imu_, frame.t_start_s, frame.period_s, T_lidar_imu_.rotation(), R)) {
    delta.linear() = R;
    used_imu = true;
  }
  return delta;
}

Eigen::Isometry3d Odometry::skipFrame(const FrameInput& frame) {
  bool used_imu = false;
  const Eigen::Isometry3d delta = predictedDelta(frame, used_imu);
  const double t_frame = frame.t_start_s + frame.t_ref_s;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (!poses_.empty())
    pose = poses_.back() * core::interpolate(Eigen::Isometry3d::Identity(), delta,
                                             (t_frame - frame_times_.back()) / frame.period_s);
  poses_.push_back(pose);
  frame_times_.push_back(t_frame);
  return pose;
}

FrameResult Odometry::registerFrame(const FrameInput& frame) {
  FrameResult out;
  bool used_imu = false;
  const Eigen::Isometry3d delta = predictedDelta(frame, used_imu);
  out.used_imu = used_imu;
  out.deskewed = config_.deskew ? deskew(*frame.cloud, delta, frame.period_s, frame.t_ref_s)
                                : frame.cloud->xyz;
  const auto cropped = cropRange(out.deskewed, config_.min_range_m, config_.max_range_m);
  const auto for_map = core::voxelDownsample(cropped, 0.5 * config_.voxel_m);
  const auto source = core::voxelDownsample(for_map, 1.5 * config_.voxel_m);

  const double t_frame = frame.t_start_s + frame.t_ref_s;
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
  if (!poses_.empty()) {
    const double dt = t_frame - frame_times_.back();
    initial = poses_.back() *
              core::interpolate(Eigen::Isometry3d::Identity(), delta, dt / frame.period_s);
  }
  const double sigma = threshold() / 3.0;
  out.threshold_m = 3.0 * sigma;
  std::vector<uint8_t> on_ground;
  if (config_.ground_as_plane) {
    const double z = groundHeight(cropped);
    on_ground.resize(source.size(), 0);
    if (std::isfinite(z))
      for (std::size_t i = 0; i < source.size(); ++i)
        on_ground[i] = std::abs(source[i].z() - z) < config_.ground_band_m;
  }
  IcpResult icp;
  icp.T_map_scan = initial;
  if (!poses_.empty())
    icp = alignPointToPoint(source, map_, initial, 3.0 * sigma, sigma / 3.0, config_.icp,
                            config_.ground_as_plane ? &on_ground : nullptr);
  out.T_world_lidar = icp.T_map_scan;
  out.correspondences = icp.correspondences;
  out.iterations = icp.iterations;

  // Model error of the prediction, once the ego moves.
  const Eigen::Isometry3d deviation = initial.inverse() * out.T_world_lidar;
  if (!poses_.empty() &&
      (out.T_world_lidar.translation() - poses_.back().translation()).norm() >
          config_.min_motion_m * (t_frame - frame_times_.back()) / frame.period_s) {
    const double theta = Eigen::AngleAxisd(deviation.rotation()).angle();
    const double err =
        2.0 * config_.max_range_m * std::sin(theta / 2.0) + deviation.translation().norm();
    model_error_sq_sum_ += err * err;
    ++model_error_count_;
  }
  map_.add(transformed(for_map, out.T_world_lidar));
  map_.removeFarFrom(out.T_world_lidar.translation().cast<float>(), config_.max_range_m);
  poses_.push_back(out.T_world_lidar);
  frame_times_.push_back(t_frame);
  return out;
}

}  // namespace unilips::odometry
