#pragma once
// KITTI odometry / SemanticKITTI sequence (sequences/NN):
//   velodyne/*.bin            scans (frames, sorted by name)
//   times.txt                 one time (s) per frame, required
//   calib.txt                 P0..P3 and Tr (velodyne -> camera 0), required
//   poses.txt                 optional; camera-0 poses, one per frame. When present it must have
//                             exactly one line per frame (else InputError); when absent,
//                             referencePoses() is empty.
//   labels/<frame>.label      optional SemanticKITTI labels
//   image_0..image_3/*.png    optional; only folders present become cameras, sized from their
//                             first image
// The format gives no sweep start/end times, so scans carry no per-point time, and no IMU.
#include "unilips/io/kitti_calib.hpp"
#include "unilips/io/sequence.hpp"

namespace unilips::io {

class KittiOdometrySequence : public Sequence {
 public:
  explicit KittiOdometrySequence(const std::filesystem::path& seq_dir);

  std::string format() const override { return "kitti_odometry"; }
  const std::filesystem::path& root() const override { return root_; }
  std::size_t numFrames() const override { return scans_.size(); }
  std::string frameName(std::size_t i) const override;
  double frameTime(std::size_t i) const override;
  std::optional<std::pair<double, double>> sweepTimes(std::size_t i) const override;
  core::PointCloud scan(std::size_t i) const override;
  const std::vector<core::Camera>& cameras() const override { return cameras_; }
  cv::Mat image(std::size_t camera, std::size_t i) const override;
  const std::vector<core::ImuSample>& imu() const override { return imu_; }
  std::optional<std::vector<Eigen::Isometry3d>> referencePoses() const override;
  std::optional<std::vector<uint32_t>> labels(std::size_t i) const override;

  // Extras of this format.
  const std::filesystem::path& scanPath(std::size_t i) const;
  const CalibFile& calib() const { return calib_; }
  const Eigen::Isometry3d& T_cam0_lidar() const { return T_cam0_lidar_; }  // Tr

 private:
  std::filesystem::path root_;
  std::vector<std::filesystem::path> scans_;
  std::vector<double> times_;
  CalibFile calib_;
  Eigen::Isometry3d T_cam0_lidar_ = Eigen::Isometry3d::Identity();
  std::vector<core::Camera> cameras_;
  std::vector<std::filesystem::path> camera_dirs_;
  std::vector<core::ImuSample> imu_;  // always empty
  std::optional<std::vector<Eigen::Isometry3d>> reference_;
};

}  // namespace unilips::io
