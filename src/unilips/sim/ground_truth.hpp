#pragma once
// Ground-truth boxes of the actors, and the simulator's calibration (KITTI-like rig).
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "unilips/core/camera.hpp"
#include "unilips/sim/world.hpp"

namespace unilips::sim {

// One actor's box at one time, in the LiDAR frame at that time.
struct GtBox {
  uint16_t track_id = 0;
  uint16_t label = 0;  // static class (car, truck, bicyclist, person)
  bool moving = false;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    // m, box centre
  Eigen::Vector3f size_lwh = Eigen::Vector3f::Zero();  // m
  double yaw = 0;                                      // rad about the LiDAR z axis
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, world velocity in LiDAR axes
  int num_points = 0;                                  // LiDAR points of the frame on it
};

// Boxes of the actors active at time t within max_range_m of the sensor.
std::vector<GtBox> boxesAt(const World& world, const Eigen::Isometry3d& T_world_lidar, double t,
                           double max_range_m);
// True when the world point lies inside the actor's box at time t, grown by margin_m.
bool insideBox(const Actor& actor, double t, const Eigen::Vector3d& p_world, double margin_m);
// Text form, one box per line after a '#' header (see README "Simulator output").
std::string formatBoxes(const std::vector<GtBox>& boxes);

// The rig: T_velo_imu (IMU -> LiDAR) and the nominal left colour camera (KITTI-like values).
Eigen::Isometry3d rigTveloImu();
core::Camera rigCamera();
// The camera the simulator renders with: the written calibration perturbed by a seeded rotation
// of error_deg and translation of error_m (real rigs are never calibrated exactly).
core::Camera perturbedCamera(const core::Camera& nominal, uint64_t seed, double error_deg,
                             double error_m);

}  // namespace unilips::sim
