#include "unilips/sim/kitti_writer.hpp"

#include <fmt/format.h>

#include <cmath>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/oxts.hpp"
#include "unilips/io/timestamps.hpp"

namespace unilips::sim {
namespace {

std::string row(const Eigen::MatrixXd& m) {
  std::string s;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) s += fmt::format(" {:.9e}", m(r, c));
  return s;
}

constexpr double kEarthRadius = 6378137.0, kLat0 = 49.0, kLon0 = 8.4;

}  // namespace

void writeKittiCalib(const std::filesystem::path& dir, const core::Camera& camera,
                     const Eigen::Isometry3d& T_velo_imu) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> P0 = camera.P;
  P0.col(3).setZero();
  std::string cc = "calib_time: simulated\ncorner_dist: 0.0\n";
  for (int i : {0, 2}) {
    cc += fmt::format("S_0{}: {} {}\n", i, camera.width, camera.height);
    cc += fmt::format("K_0{}:{}\n", i, row(camera.K()));
    cc += fmt::format("D_0{}: 0 0 0 0 0\n", i);
    cc += fmt::format("R_0{}:{}\nT_0{}: 0 0 0\n", i, row(I), i);
    cc += fmt::format("S_rect_0{}: {} {}\n", i, camera.width, camera.height);
    cc += fmt::format("R_rect_0{}:{}\n", i, row(I));
    cc += fmt::format("P_rect_0{}:{}\n", i, row(i == 0 ? P0 : camera.P));
  }
  io::writeTextAtomic(dir / "calib_cam_to_cam.txt", cc);
  const Eigen::Isometry3d& T = camera.T_cam_lidar;  // R_rect_00 = I
  io::writeTextAtomic(dir / "calib_velo_to_cam.txt",
                      fmt::format("calib_time: simulated\nR:{}\nT:{}\ndelta_f: 0 0\ndelta_c: 0 0\n",
                                  row(T.rotation()), row(T.translation().transpose())));
  io::writeTextAtomic(dir / "calib_imu_to_velo.txt",
                      fmt::format("calib_time: simulated\nR:{}\nT:{}\n", row(T_velo_imu.rotation()),
                                  row(T_velo_imu.translation().transpose())));
}

void writeOxts(const std::filesystem::path& dir, const Trajectory& body,
               const std::vector<core::ImuSample>& imu, double epoch_s) {
  const double scale = std::cos(kLat0 * M_PI / 180.0);
  const Eigen::Vector3d origin = body.pose(imu.front().t).translation();
  const double mx0 = scale * kEarthRadius * kLon0 * M_PI / 180.0;
  const double my0 = scale * kEarthRadius * std::log(std::tan((90.0 + kLat0) * M_PI / 360.0));
  std::vector<double> times;
  for (std::size_t k = 0; k < imu.size(); ++k) {
    const double t = imu[k].t;
    const Eigen::Isometry3d T = body.pose(t);
    const Eigen::Matrix3d R = T.rotation();
    const Eigen::Vector3d p = T.translation() - origin;
    const Eigen::Vector3d v = body.motion(t).velocity_world;
    const Eigen::Vector3d v_body = R.transpose() * v;
    io::OxtsRecord r;
    r.lon = (mx0 + p.x()) / (scale * kEarthRadius) * 180.0 / M_PI;
    r.lat = 360.0 / M_PI * std::atan(std::exp((my0 + p.y()) / (scale * kEarthRadius))) - 90.0;
    r.alt = 110.0 + T.translation().z();
    r.yaw = std::atan2(R(1, 0), R(0, 0));
    r.pitch = std::asin(-R(2, 0));
    r.roll = std::atan2(R(2, 1), R(2, 2));
    r.vn = v.y();
    r.ve = v.x();
    r.vf = v_body.x();
    r.vl = v_body.y();
    r.vu = v.z();
    r.ax = r.af = imu[k].accel_m_s2.x();
    r.ay = r.al = imu[k].accel_m_s2.y();
    r.az = r.au = imu[k].accel_m_s2.z();
    r.wx = r.wf = imu[k].gyro_rad_s.x();
    r.wy = r.wl = imu[k].gyro_rad_s.y();
    r.wz = r.wu = imu[k].gyro_rad_s.z();
    r.pos_accuracy = 0.02;
    r.vel_accuracy = 0.02;
    r.navstat = 4;
    r.numsats = 10;
    r.posmode = r.velmode = r.orimode = 4;
    io::writeOxtsFile(dir / "data" / fmt::format("{:010d}.txt", k), r);
    times.push_back(epoch_s + t);
  }
  io::writeTimestamps(dir / "timestamps.txt", times);
  io::writeTextAtomic(dir / "dataformat.txt",
                      "lat lon alt roll pitch yaw vn ve vf vl vu ax ay az af al au wx wy wz wf wl "
                      "wu pos_accuracy vel_accuracy navstat numsats posmode velmode orimode\n"
                      "(simulated: exact pose; ax..wz are the noisy IMU with gravity included)\n");
}

}  // namespace unilips::sim
