#pragma once
// KITTI raw drive (…_drive_NNNN_sync) and the simulator's output, which uses the same layout:
//   velodyne_points/{data/*.bin, timestamps.txt, timestamps_start.txt, timestamps_end.txt}
//   image_0[0-3]/{data/*.png, timestamps.txt}   any subset, images named like the scans
//   oxts/{data/*.txt, timestamps.txt}           any rate (KITTI: 10 Hz, simulator: 100 Hz)
//   calib_cam_to_cam.txt, calib_velo_to_cam.txt (needed when there are images),
//   calib_imu_to_velo.txt (needed when there is oxts/), in the drive folder or its parent
//   gt/labels/<frame>.label                     optional ground truth (simulator)
// Frames are the sorted velodyne .bin files; timestamps.txt must have one line per frame, and
// so must timestamps_start/_end when present (then scans get per-point times, see
// sweepPointTimes). Every OXTS record becomes an IMU sample (gravity included in accel).
// Reference poses T_velo0_veloi = T_velo_imu inv(T_world_imu(t0)) T_world_imu(ti)
// inv(T_velo_imu), with T_world_imu interpolated between the OXTS records bracketing the frame
// time (extrapolated from the end segment for at most kMaxOxtsExtrapolation_s).
#include "unilips/io/oxts.hpp"
#include "unilips/io/sequence.hpp"

namespace unilips::io {

class KittiRawSequence : public Sequence {
 public:
  // Frame times may lie this far outside the OXTS time range (s); further is an InputError.
  static constexpr double kMaxOxtsExtrapolation_s = 0.2;

  explicit KittiRawSequence(const std::filesystem::path& drive_dir);

  std::string format() const override { return "kitti_raw"; }
  const std::filesystem::path& root() const override { return root_; }
  std::size_t numFrames() const override { return scans_.size(); }
  std::string frameName(std::size_t i) const override;
  double frameTime(std::size_t i) const override;
  std::optional<std::pair<double, double>> sweepTimes(std::size_t i) const override;
  core::PointCloud scan(std::size_t i) const override;
  const std::vector<core::Camera>& cameras() const override { return cameras_; }
  cv::Mat image(std::size_t camera, std::size_t i) const override;
  // From image_0i/timestamps.txt (line i); empty without the file or past its end.
  std::optional<double> imageTime(std::size_t camera, std::size_t i) const override;
  const std::vector<core::ImuSample>& imu() const override { return imu_; }
  Eigen::Isometry3d T_lidar_imu() const override { return T_velo_imu_; }
  std::optional<std::vector<Eigen::Isometry3d>> referencePoses() const override;
  std::optional<std::vector<uint32_t>> labels(std::size_t i) const override;
  std::optional<std::vector<core::Box3>> boxes(std::size_t i) const override;
  std::optional<cv::Mat> depth(std::size_t camera, std::size_t i) const override;

  // Extras of this format.
  const std::filesystem::path& scanPath(std::size_t i) const;
  const std::vector<double>& imageTimes(std::size_t camera) const;  // empty without the file
  const std::vector<OxtsRecord>& oxtsRecords() const { return oxts_; }
  const std::vector<double>& oxtsTimes() const { return oxts_times_; }
  const Eigen::Isometry3d& T_velo_imu() const { return T_velo_imu_; }

 private:
  std::filesystem::path root_;
  std::vector<std::filesystem::path> scans_;
  std::vector<double> times_, sweep_start_, sweep_end_;
  std::vector<core::Camera> cameras_;
  std::vector<std::filesystem::path> camera_dirs_;  // image_0i/data per camera
  std::vector<std::vector<double>> camera_times_;
  std::vector<OxtsRecord> oxts_;
  std::vector<double> oxts_times_;
  std::vector<core::ImuSample> imu_;
  Eigen::Isometry3d T_velo_imu_ = Eigen::Isometry3d::Identity();
  std::optional<std::vector<Eigen::Isometry3d>> reference_;
};

// Calibration file `name` in dir or, as in the KITTI layout, in its parent; throws InputError
// naming dir/name when neither has it.
std::filesystem::path findCalibFile(const std::filesystem::path& dir, const std::string& name);

}  // namespace unilips::io
