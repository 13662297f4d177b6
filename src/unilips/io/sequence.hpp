#pragma once
// A driving log read frame by frame. Opening a sequence caches its small metadata (frame list,
// calibration, timestamps, IMU, reference poses); scans, images and labels are read from disk
// on each call, so a long log is never held in memory. Readers throw InputError on bad input.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "unilips/core/box.hpp"
#include "unilips/core/camera.hpp"
#include "unilips/core/imu.hpp"
#include "unilips/core/point_cloud.hpp"

namespace unilips::io {

class Sequence {
 public:
  virtual ~Sequence() = default;
  virtual std::string format() const = 0;  // "kitti_raw" | "kitti_odometry"
  virtual const std::filesystem::path& root() const = 0;
  virtual std::size_t numFrames() const = 0;
  virtual std::string frameName(std::size_t i) const = 0;  // file stem, e.g. "0000000000"
  virtual double frameTime(std::size_t i) const = 0;       // s (KITTI raw: timestamps.txt)
  // Sweep start/end times (s) when the log gives them (KITTI raw timestamps_start/_end).
  virtual std::optional<std::pair<double, double>> sweepTimes(std::size_t i) const = 0;
  // Reads scan i; time_s is filled from the azimuth when sweep times are known
  // (see sweepPointTimes).
  virtual core::PointCloud scan(std::size_t i) const = 0;
  virtual const std::vector<core::Camera>& cameras() const = 0;
  virtual cv::Mat image(std::size_t camera, std::size_t i) const = 0;  // BGR 8-bit
  // Exposure time (s, log clock) of camera's image of frame i, when the log gives one.
  virtual std::optional<double> imageTime(std::size_t camera, std::size_t i) const {
    (void)camera, (void)i;
    return std::nullopt;
  }
  virtual const std::vector<core::ImuSample>& imu() const = 0;  // all samples, sorted
  // IMU -> LiDAR extrinsic (maps IMU-frame vectors into the LiDAR frame); identity without IMU.
  virtual Eigen::Isometry3d T_lidar_imu() const { return Eigen::Isometry3d::Identity(); }
  // Reference trajectory T_lidar0_lidari per frame (KITTI raw: OXTS interpolated at frame
  // times; odometry: poses.txt converted to the LiDAR frame inv(Tr) P Tr), if present.
  virtual std::optional<std::vector<Eigen::Isometry3d>> referencePoses() const = 0;
  // Per-point labels for frame i if the log has them (SemanticKITTI labels/, or gt/labels/).
  virtual std::optional<std::vector<uint32_t>> labels(std::size_t i) const = 0;
  // Ground-truth boxes of frame i in its LiDAR frame (the simulator's gt/boxes/), if present.
  virtual std::optional<std::vector<core::Box3>> boxes(std::size_t) const { return std::nullopt; }
  // Ground-truth depth image of a camera at frame i (CV_32F metres, 0 = none; the simulator's
  // gt/depth_<camera>/), if present.
  virtual std::optional<cv::Mat> depth(std::size_t, std::size_t) const { return std::nullopt; }
};

// Detects the layout: velodyne_points/ -> KITTI raw drive, velodyne/ -> KITTI odometry
// sequence. Throws InputError naming dir when it is neither.
std::unique_ptr<Sequence> openSequence(const std::filesystem::path& dir);

// Per-point time within a sweep of the given duration (s), from the azimuth. Convention (KITTI
// HDL-64E and our simulator): the sweep starts facing backwards (-x), rotates clockwise seen
// from above (-x -> +y -> +x -> -y), and faces forward (+x) at mid-sweep:
//   t = (pi - atan2(y, x)) / (2 pi) * duration, clamped to [0, duration],
// with the fast atan2 (core/atan_lanes.hpp): within 1e-6 s of that for a 0.1 s sweep.
void sweepPointTimes(core::PointCloud& cloud, double duration_s);

// Throws std::out_of_range ("<what> index i out of range (n)") when i >= n.
void checkIndex(std::size_t i, std::size_t n, const char* what);

// Regular files in dir whose name ends with ext (e.g. ".bin"), sorted by name. Empty when dir
// does not exist.
std::vector<std::filesystem::path> sortedFiles(const std::filesystem::path& dir,
                                               const std::string& ext);

}  // namespace unilips::io
