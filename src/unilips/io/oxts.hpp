#pragma once
// KITTI raw OXTS (GPS/INS) records: one text file per record with 30 numbers (see the drive's
// oxts/dataformat.txt), and the devkit's conversion to poses.
//
// Accelerations: ax, ay, az (and af, al, au) are specific force as an accelerometer measures
// it, gravity included: at rest or cruising on level road az is about +9.8 m/s^2 (the real drive
// 0013 gives az = 9.61..9.85, mean |a| ~ 9.7). This is what core::ImuSample expects.
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

#include "unilips/core/imu.hpp"

namespace unilips::io {

struct OxtsRecord {
  double lat = 0, lon = 0;        // deg
  double alt = 0;                 // m
  double roll = 0;                // rad, 0 = level, positive = left side up
  double pitch = 0;               // rad, 0 = level, positive = front down
  double yaw = 0;                 // rad, 0 = east, positive = counter-clockwise
  double vn = 0, ve = 0;          // m/s, north, east
  double vf = 0, vl = 0;          // m/s, forward, leftward (parallel to the earth's surface)
  double vu = 0;                  // m/s, upward
  double ax = 0, ay = 0, az = 0;  // m/s^2, vehicle front, left, top (gravity included)
  double af = 0, al = 0, au = 0;  // m/s^2, forward, leftward, upward
  double wx = 0, wy = 0, wz = 0;  // rad/s, about vehicle x, y, z
  double wf = 0, wl = 0, wu = 0;  // rad/s, about forward, leftward, upward axes
  double pos_accuracy = 0;        // m, north/east
  double vel_accuracy = 0;        // m/s, north/east
  int navstat = 0, numsats = 0, posmode = 0, velmode = 0, orimode = 0;
};

// Throws InputError when the file is missing or does not hold exactly 30 numbers.
OxtsRecord readOxtsFile(const std::filesystem::path& path);
// Writes one line of 30 numbers (17 significant digits); atomic.
void writeOxtsFile(const std::filesystem::path& path, const OxtsRecord& rec);

// T_world_imu per record, KITTI raw devkit convention: Mercator projection with scale
// s = cos(lat0) of the FIRST record, x = s R lon, y = s R log(tan((90 + lat) pi / 360)),
// R = 6378137 m, z = alt; rotation Rz(yaw) Ry(pitch) Rx(roll). Not normalised to the first pose.
std::vector<Eigen::Isometry3d> oxtsPoses(const std::vector<OxtsRecord>& records);

// gyro = (wx, wy, wz), accel = (ax, ay, az), in the IMU frame (x forward, y left, z up).
core::ImuSample oxtsToImu(const OxtsRecord& rec, double t);

}  // namespace unilips::io
