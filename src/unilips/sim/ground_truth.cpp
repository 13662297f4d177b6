#include "unilips/sim/ground_truth.hpp"

#include <fmt/format.h>

#include <cmath>

#include "unilips/core/labels.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/sim/random.hpp"

namespace unilips::sim {

std::vector<GtBox> boxesAt(const World& world, const Eigen::Isometry3d& T_world_lidar, double t,
                           double max_range_m) {
  const Eigen::Isometry3d T_lidar_world = T_world_lidar.inverse();
  std::vector<GtBox> out;
  for (const Actor& a : world.actors) {
    if (!a.trajectory.activeAt(t)) continue;
    const Eigen::Isometry3d T_world_body = a.trajectory.pose(t);
    const Eigen::Vector3d bottom = T_lidar_world * T_world_body.translation();
    if (bottom.head<2>().norm() > max_range_m) continue;
    GtBox b;
    b.track_id = a.track_id;
    b.label = a.label;
    b.moving = a.moving;
    b.size_lwh = a.size_lwh;
    const Eigen::Matrix3d R = T_lidar_world.rotation() * T_world_body.rotation();
    b.centre = T_lidar_world * (T_world_body * Eigen::Vector3d(0, 0, a.size_lwh.z() / 2.0));
    b.yaw = std::atan2(R(1, 0), R(0, 0));
    b.velocity = T_lidar_world.rotation() * a.trajectory.motion(t).velocity_world;
    out.push_back(b);
  }
  return out;
}

bool insideBox(const Actor& actor, double t, const Eigen::Vector3d& p_world, double margin_m) {
  const Eigen::Vector3d p = actor.trajectory.pose(t).inverse() * p_world;
  const Eigen::Vector3d half = actor.size_lwh.cast<double>() / 2.0;
  return std::abs(p.x()) <= half.x() + margin_m && std::abs(p.y()) <= half.y() + margin_m &&
         p.z() >= -margin_m && p.z() <= actor.size_lwh.z() + margin_m;
}

std::string formatBoxes(const std::vector<GtBox>& boxes) {
  std::string s =
      "# track_id class moving x y z length width height yaw vx vy vz num_points"
      "  (LiDAR frame at the frame time; m, rad, m/s)\n";
  for (const GtBox& b : boxes)
    s += fmt::format(
        "{} {} {} {:.4f} {:.4f} {:.4f} {:.3f} {:.3f} {:.3f} {:.5f} {:.3f} {:.3f} {:.3f} {}\n",
        b.track_id, core::labelName(b.label), b.moving ? 1 : 0, b.centre.x(), b.centre.y(),
        b.centre.z(), b.size_lwh.x(), b.size_lwh.y(), b.size_lwh.z(), b.yaw, b.velocity.x(),
        b.velocity.y(), b.velocity.z(), b.num_points);
  return s;
}

Eigen::Isometry3d rigTveloImu() {
  // IMU 0.81 m behind, 0.32 m left of and 0.80 m below the LiDAR, as on the KITTI car.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << -0.81, 0.32, -0.80;
  return T;
}

core::Camera rigCamera() {
  core::Camera c;
  c.name = "image_02";
  c.width = 1242;
  c.height = 375;
  c.P << 721.5377, 0, 609.5593, 44.85728, 0, 721.5377, 172.854, 0.2163791, 0, 0, 1, 0.002745884;
  // LiDAR (x fwd, y left, z up) -> rectified camera 0 (x right, y down, z fwd), 0.27 m behind.
  c.T_cam_lidar.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.T_cam_lidar.translation() << 0.0, -0.076, -0.272;
  return c;
}

core::Camera perturbedCamera(const core::Camera& nominal, uint64_t seed, double error_deg,
                             double error_m) {
  CounterRng rng(seed, 0xCA, 0);
  const Eigen::Vector3d rot(rng.normal(), rng.normal(), rng.normal());
  const Eigen::Vector3d trans(rng.normal(), rng.normal(), rng.normal());
  core::Vector6d xi;
  xi << trans.normalized() * error_m, rot.normalized() * error_deg * M_PI / 180;
  core::Camera cam = nominal;
  cam.T_cam_lidar = core::expSE3(xi) * nominal.T_cam_lidar;
  return cam;
}

}  // namespace unilips::sim
