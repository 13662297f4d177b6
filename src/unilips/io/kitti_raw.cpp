#include "unilips/io/kitti_raw.hpp"

#include <algorithm>
#include <cmath>

#include "unilips/core/se3.hpp"
#include "unilips/io/boxes_file.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/kitti_calib.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/timestamps.hpp"

namespace unilips::io {
namespace fs = std::filesystem;

namespace {

std::vector<double> readFrameTimes(const fs::path& file, std::size_t frames) {
  std::vector<double> t = readTimestamps(file);
  if (t.size() != frames) {
    throw InputError(file, "has " + std::to_string(t.size()) +
                               " timestamps but velodyne_points/data has " +
                               std::to_string(frames) + " scans");
  }
  return t;
}

// T_world_imu at time t from the records' poses, interpolated (or briefly extrapolated).
Eigen::Isometry3d poseAt(const std::vector<double>& times,
                         const std::vector<Eigen::Isometry3d>& poses, double t,
                         const fs::path& file, double max_extrapolation_s) {
  if (times.size() == 1 || t < times.front() - max_extrapolation_s ||
      t > times.back() + max_extrapolation_s) {
    if (times.size() == 1 && std::abs(t - times.front()) <= 1e-9) return poses.front();
    throw InputError(file, "frame time " + std::to_string(t) + " s lies outside the OXTS range " +
                               std::to_string(times.front()) + ".." + std::to_string(times.back()) +
                               " s");
  }
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  std::size_t k = static_cast<std::size_t>(it - times.begin());
  k = std::clamp<std::size_t>(k, 1, times.size() - 1);  // segment [k-1, k]
  const double dt = times[k] - times[k - 1];
  const double s = dt > 0 ? (t - times[k - 1]) / dt : 0.0;
  return core::interpolate(poses[k - 1], poses[k], s);
}

}  // namespace

fs::path findCalibFile(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  if (fs::is_regular_file(dir / name, ec)) return dir / name;
  if (fs::is_regular_file(dir.parent_path() / name, ec)) return dir.parent_path() / name;
  throw InputError(dir / name,
                   "missing calibration file (also looked in " + dir.parent_path().string() + ")");
}

KittiRawSequence::KittiRawSequence(const fs::path& drive_dir) : root_(drive_dir) {
  // Normalise "drive/" to "drive" so that parent_path() is the date folder.
  if (!root_.has_filename()) root_ = root_.parent_path();
  const fs::path velo = root_ / "velodyne_points";
  scans_ = sortedFiles(velo / "data", ".bin");
  if (scans_.empty()) throw InputError(velo / "data", "no .bin scans");
  times_ = readFrameTimes(velo / "timestamps.txt", scans_.size());
  std::error_code ec;
  if (fs::exists(velo / "timestamps_start.txt", ec) ||
      fs::exists(velo / "timestamps_end.txt", ec)) {
    sweep_start_ = readFrameTimes(velo / "timestamps_start.txt", scans_.size());
    sweep_end_ = readFrameTimes(velo / "timestamps_end.txt", scans_.size());
    for (std::size_t i = 0; i < scans_.size(); ++i) {
      if (sweep_end_[i] < sweep_start_[i]) {
        throw InputError(velo / "timestamps_end.txt",
                         "sweep " + std::to_string(i) + " ends before it starts");
      }
    }
  }

  // Cameras: every image_0i folder present.
  std::optional<CalibFile> cam_to_cam, velo_to_cam;
  for (int c = 0; c < 4; ++c) {
    const fs::path dir = root_ / ("image_0" + std::to_string(c));
    if (!fs::is_directory(dir / "data", ec)) continue;
    if (!cam_to_cam) {
      cam_to_cam = readCalibFile(findCalibFile(root_, "calib_cam_to_cam.txt"));
      velo_to_cam = readCalibFile(findCalibFile(root_, "calib_velo_to_cam.txt"));
    }
    cameras_.push_back(kittiRawCamera(*cam_to_cam, *velo_to_cam, c));
    camera_dirs_.push_back(dir / "data");
    camera_times_.push_back(fs::exists(dir / "timestamps.txt", ec)
                                ? readTimestamps(dir / "timestamps.txt")
                                : std::vector<double>{});
  }

  // OXTS: all records with their own timestamps.
  const fs::path oxts_dir = root_ / "oxts";
  if (!fs::is_directory(oxts_dir, ec)) return;
  T_velo_imu_ = kittiRawTveloImu(readCalibFile(findCalibFile(root_, "calib_imu_to_velo.txt")));
  const std::vector<fs::path> files = sortedFiles(oxts_dir / "data", ".txt");
  oxts_times_ = readTimestamps(oxts_dir / "timestamps.txt");
  if (oxts_times_.size() != files.size()) {
    throw InputError(oxts_dir / "timestamps.txt", "has " + std::to_string(oxts_times_.size()) +
                                                      " timestamps but oxts/data has " +
                                                      std::to_string(files.size()) + " records");
  }
  if (files.empty()) return;
  oxts_.reserve(files.size());
  imu_.reserve(files.size());
  for (std::size_t k = 0; k < files.size(); ++k) {
    oxts_.push_back(readOxtsFile(files[k]));
    imu_.push_back(oxtsToImu(oxts_.back(), oxts_times_[k]));
  }
  // Shift the Mercator origin (~5e6 m away) to the first record: relative poses are the same,
  // and composing them no longer loses ~1e-9 m to round-off.
  std::vector<Eigen::Isometry3d> T_world_imu = oxtsPoses(oxts_);
  const Eigen::Vector3d origin = T_world_imu.front().translation();
  for (Eigen::Isometry3d& T : T_world_imu) T.translation() -= origin;
  const fs::path ts_file = oxts_dir / "timestamps.txt";
  const Eigen::Isometry3d T_imu_velo = T_velo_imu_.inverse();
  const Eigen::Isometry3d T_imu0_world =
      poseAt(oxts_times_, T_world_imu, times_.front(), ts_file, kMaxOxtsExtrapolation_s).inverse();
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(times_.size());
  for (double t : times_) {
    const Eigen::Isometry3d T_world_imui =
        poseAt(oxts_times_, T_world_imu, t, ts_file, kMaxOxtsExtrapolation_s);
    poses.push_back(T_velo_imu_ * T_imu0_world * T_world_imui * T_imu_velo);
  }
  reference_ = std::move(poses);
}

std::string KittiRawSequence::frameName(std::size_t i) const {
  return scanPath(i).stem().string();
}

const fs::path& KittiRawSequence::scanPath(std::size_t i) const {
  checkIndex(i, scans_.size(), "frame");
  return scans_[i];
}

double KittiRawSequence::frameTime(std::size_t i) const {
  checkIndex(i, times_.size(), "frame");
  return times_[i];
}

std::optional<std::pair<double, double>> KittiRawSequence::sweepTimes(std::size_t i) const {
  checkIndex(i, scans_.size(), "frame");
  if (sweep_start_.empty()) return std::nullopt;
  return std::make_pair(sweep_start_[i], sweep_end_[i]);
}

core::PointCloud KittiRawSequence::scan(std::size_t i) const {
  core::PointCloud cloud = readKittiBin(scanPath(i));
  if (const auto sweep = sweepTimes(i)) sweepPointTimes(cloud, sweep->second - sweep->first);
  return cloud;
}

cv::Mat KittiRawSequence::image(std::size_t camera, std::size_t i) const {
  checkIndex(camera, cameras_.size(), "camera");
  return readColorImage(camera_dirs_[camera] / (frameName(i) + ".png"));
}

std::optional<double> KittiRawSequence::imageTime(std::size_t camera, std::size_t i) const {
  const auto& t = imageTimes(camera);
  if (i < t.size()) return t[i];
  return std::nullopt;
}

const std::vector<double>& KittiRawSequence::imageTimes(std::size_t camera) const {
  checkIndex(camera, cameras_.size(), "camera");
  return camera_times_[camera];
}

std::optional<std::vector<Eigen::Isometry3d>> KittiRawSequence::referencePoses() const {
  return reference_;
}

std::optional<std::vector<uint32_t>> KittiRawSequence::labels(std::size_t i) const {
  const fs::path file = root_ / "gt" / "labels" / (frameName(i) + ".label");
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  return readLabels(file, kittiBinPointCount(scans_[i]));
}

std::optional<std::vector<core::Box3>> KittiRawSequence::boxes(std::size_t i) const {
  checkIndex(i, numFrames(), "frame");
  const fs::path file = root_ / "gt" / "boxes" / (frameName(i) + ".txt");
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  return readFrameBoxes(file);
}

std::optional<cv::Mat> KittiRawSequence::depth(std::size_t camera, std::size_t i) const {
  checkIndex(camera, cameras().size(), "camera");
  checkIndex(i, numFrames(), "frame");
  const fs::path file =
      root_ / "gt" / ("depth_" + cameras()[camera].name) / (frameName(i) + ".png");
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  return readDepthPng(file);
}

}  // namespace unilips::io
