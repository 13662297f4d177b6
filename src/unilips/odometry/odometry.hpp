#pragma once
// f_pose: LiDAR odometry by scan-to-local-map point-to-point ICP (§3.1): deskew with the
// constant-velocity model (rotation from the gyro when an IMU covers the sweep), voxel
// downsampling, an adaptive correspondence threshold from the model's past prediction errors,
// a robust kernel, and a local voxel map around the sensor.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "unilips/core/imu.hpp"
#include "unilips/core/point_cloud.hpp"
#include "unilips/core/voxel_hash_map.hpp"
#include "unilips/odometry/registration.hpp"

namespace unilips::odometry {

struct OdometryConfig {
  double max_range_m = 100.0;  // points farther are dropped (and the map is kept this wide)
  double min_range_m = 3.0;    // points nearer are dropped (ego car, rack)
  double voxel_m = 1.0;        // map voxel; the registration source uses 1.5x, the map 0.5x
  std::size_t max_points_per_voxel = 20;
  // Correspondence threshold before any motion was seen, m. A log may start at speed: on the
  // highway (26 m/s, 2.6 m per sweep) 2 m lost the first sweep and, with it, the velocity model
  // for good (t_rel 100 %); 5 m covers 50 m/s at 10 Hz.
  double initial_threshold_m = 5.0;
  double min_motion_m = 0.1;         // model errors are collected only once the ego moved this far
  bool deskew = true;
  // Ground points (within ground_band_m of the road height found under the sensor) are
  // registered point-to-plane along the up axis; false = plain point-to-point everywhere.
  bool ground_as_plane = true;
  double ground_band_m = 0.25;
  IcpConfig icp;
};

struct FrameInput {
  const core::PointCloud* cloud = nullptr;  // sensor frame, time_s since sweep start
  double t_start_s = 0;                     // sweep start on the log clock
  double period_s = 0.1;                    // sweep duration
  double t_ref_s = 0.05;                    // frame reference time since sweep start (pose time)
};

struct FrameResult {
  Eigen::Isometry3d T_world_lidar = Eigen::Isometry3d::Identity();  // at the reference time
  std::vector<Eigen::Vector3f> deskewed;  // the input points moved to the reference time
  std::size_t correspondences = 0;
  int iterations = 0;
  double threshold_m = 0;
  bool used_imu = false;
};

class Odometry {
 public:
  explicit Odometry(OdometryConfig config = {});
  // IMU samples (IMU frame) and the IMU -> LiDAR transform; used for the rotation prior.
  void setImu(std::vector<core::ImuSample> imu, const Eigen::Isometry3d& T_lidar_imu);
  FrameResult registerFrame(const FrameInput& frame);
  // A frame without usable points (unreadable or empty; frame.cloud is not read): its pose is
  // the constant-velocity prediction and the map is left as it is.
  Eigen::Isometry3d skipFrame(const FrameInput& frame);
  const std::vector<Eigen::Isometry3d>& poses() const { return poses_; }
  const core::VoxelHashMap& localMap() const { return map_; }

 private:
  double threshold() const;
  Eigen::Isometry3d predictedDelta(const FrameInput& frame, bool& used_imu) const;

  OdometryConfig config_;
  core::VoxelHashMap map_;
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<double> frame_times_;
  std::vector<core::ImuSample> imu_;
  Eigen::Isometry3d T_lidar_imu_ = Eigen::Isometry3d::Identity();
  double model_error_sq_sum_ = 0;
  int model_error_count_ = 0;
};

}  // namespace unilips::odometry
