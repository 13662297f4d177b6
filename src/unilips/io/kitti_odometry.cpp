#include "unilips/io/kitti_odometry.hpp"

#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/timestamps.hpp"

namespace unilips::io {
namespace fs = std::filesystem;

KittiOdometrySequence::KittiOdometrySequence(const fs::path& seq_dir) : root_(seq_dir) {
  if (!root_.has_filename()) root_ = root_.parent_path();
  scans_ = sortedFiles(root_ / "velodyne", ".bin");
  if (scans_.empty()) throw InputError(root_ / "velodyne", "no .bin scans");
  const std::string n_scans = std::to_string(scans_.size());

  times_ = readTimesTxt(root_ / "times.txt");
  if (times_.size() != scans_.size()) {
    throw InputError(root_ / "times.txt", "has " + std::to_string(times_.size()) +
                                              " times but velodyne has " + n_scans + " scans");
  }

  calib_ = readCalibFile(root_ / "calib.txt");
  T_cam0_lidar_ = kittiOdometryTcamLidar(calib_);
  const std::vector<core::Camera> all = kittiOdometryCameras(calib_);
  std::error_code ec;
  for (const core::Camera& cam : all) {
    const std::vector<fs::path> images = sortedFiles(root_ / cam.name, ".png");
    if (images.empty()) continue;
    core::Camera c = cam;
    const cv::Mat first = readColorImage(images.front());
    c.width = first.cols;
    c.height = first.rows;
    cameras_.push_back(c);
    camera_dirs_.push_back(root_ / cam.name);
  }

  const fs::path poses_file = root_ / "poses.txt";
  if (!fs::exists(poses_file, ec)) return;
  const std::vector<Eigen::Isometry3d> P = readKittiPoses(poses_file);
  if (P.size() != scans_.size()) {
    throw InputError(poses_file, "has " + std::to_string(P.size()) + " poses but velodyne has " +
                                     n_scans + " scans");
  }
  // poses.txt holds T_cam0_0_cam0_i; in the LiDAR frame T_lidar0_lidari = inv(Tr) inv(P0) Pi Tr.
  const Eigen::Isometry3d T_lidar_cam = T_cam0_lidar_.inverse();
  const Eigen::Isometry3d P0_inv = P.front().inverse();
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(P.size());
  for (const Eigen::Isometry3d& Pi : P) poses.push_back(T_lidar_cam * P0_inv * Pi * T_cam0_lidar_);
  reference_ = std::move(poses);
}

const fs::path& KittiOdometrySequence::scanPath(std::size_t i) const {
  checkIndex(i, scans_.size(), "frame");
  return scans_[i];
}

std::string KittiOdometrySequence::frameName(std::size_t i) const {
  return scanPath(i).stem().string();
}

double KittiOdometrySequence::frameTime(std::size_t i) const {
  checkIndex(i, times_.size(), "frame");
  return times_[i];
}

std::optional<std::pair<double, double>> KittiOdometrySequence::sweepTimes(std::size_t i) const {
  checkIndex(i, scans_.size(), "frame");
  return std::nullopt;
}

core::PointCloud KittiOdometrySequence::scan(std::size_t i) const {
  return readKittiBin(scanPath(i));
}

cv::Mat KittiOdometrySequence::image(std::size_t camera, std::size_t i) const {
  checkIndex(camera, cameras_.size(), "camera");
  return readColorImage(camera_dirs_[camera] / (frameName(i) + ".png"));
}

std::optional<std::vector<Eigen::Isometry3d>> KittiOdometrySequence::referencePoses() const {
  return reference_;
}

std::optional<std::vector<uint32_t>> KittiOdometrySequence::labels(std::size_t i) const {
  const fs::path file = root_ / "labels" / (frameName(i) + ".label");
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  return readLabels(file, kittiBinPointCount(scans_[i]));
}

}  // namespace unilips::io
