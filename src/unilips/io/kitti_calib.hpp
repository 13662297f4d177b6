#pragma once
// KITTI calibration files ("key: v1 v2 ..." per line) and the cameras and extrinsics built from
// them, for KITTI raw (calib_cam_to_cam.txt, calib_velo_to_cam.txt, calib_imu_to_velo.txt) and
// KITTI odometry (calib.txt with P0..P3 and Tr). The files give rotations with 7 significant
// digits; the builders project them onto the nearest rotation (SVD), so that
// Eigen::Isometry3d::inverse() (which transposes) is exact. That moves entries by ~1e-7.
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "unilips/core/camera.hpp"

namespace unilips::io {

struct CalibFile {
  std::filesystem::path path;
  std::map<std::string, std::vector<double>> numbers;  // keys whose values are all numbers
  std::map<std::string, std::string> text;             // other keys, e.g. calib_time

  bool has(const std::string& key) const { return numbers.count(key) > 0; }
  // Throws InputError naming the file: "missing key K", "key K is not numeric" or
  // "key K has N values, expected M".
  std::vector<double> get(const std::string& key, std::size_t expected_count) const;
};

// Throws InputError when the file is missing or a non-blank line has no "key:".
CalibFile readCalibFile(const std::filesystem::path& path);

// KITTI raw camera cam_index (0..3, named "image_0i") on rectified images: P = P_rect_0i,
// T_cam_lidar = R_rect_00 * [R|T] (velo -> rectified camera 0; P_rect_0i carries the offset to
// camera i), size from S_rect_0i.
core::Camera kittiRawCamera(const CalibFile& cam_to_cam, const CalibFile& velo_to_cam,
                            int cam_index);

// T_velo_imu from calib_imu_to_velo.txt (maps IMU-frame points into the Velodyne frame).
Eigen::Isometry3d kittiRawTveloImu(const CalibFile& imu_to_velo);

// Cameras "image_0".."image_3" from an odometry calib.txt: P = Pi, T_cam_lidar = Tr. The file
// carries no image size: pass it (KITTI odometry: 1241x376 for sequences 00-02) or leave 0.
std::vector<core::Camera> kittiOdometryCameras(const CalibFile& calib_txt, int width = 0,
                                               int height = 0);

// Tr of an odometry calib.txt (velodyne -> camera 0).
Eigen::Isometry3d kittiOdometryTcamLidar(const CalibFile& calib_txt);

}  // namespace unilips::io
