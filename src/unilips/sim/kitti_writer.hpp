#pragma once
// Text files of the KITTI raw layout that the simulator writes: calibration and OXTS records.
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

#include "unilips/core/camera.hpp"
#include "unilips/core/imu.hpp"
#include "unilips/sim/path.hpp"

namespace unilips::sim {

// calib_cam_to_cam.txt (S/P/R_rect for cameras 00 and 02), calib_velo_to_cam.txt,
// calib_imu_to_velo.txt, in the KITTI raw key: value format.
void writeKittiCalib(const std::filesystem::path& dir, const core::Camera& camera,
                     const Eigen::Isometry3d& T_velo_imu);

// oxts/data/<k>.txt and oxts/timestamps.txt: the exact body trajectory as GPS/INS (Mercator
// about latitude 49 deg, the first record at the origin) and the IMU samples as ax..wz.
void writeOxts(const std::filesystem::path& dir, const Trajectory& body,
               const std::vector<core::ImuSample>& imu, double epoch_s);

}  // namespace unilips::sim
