#pragma once
// An oriented 3D box: what the boxes stage produces, the simulator's ground truth holds and the
// detection metrics compare. The frame is the caller's (the LiDAR frame at the frame time for
// per-frame boxes, the world frame inside the tracker).
#include <Eigen/Core>
#include <cstdint>

namespace unilips::core {

struct Box3 {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       // m, box centre
  Eigen::Vector3d size_lwh = Eigen::Vector3d::Zero();     // m: length (along yaw), width, height
  double yaw = 0;                                         // rad about +z, direction of the length
  Eigen::Vector2d velocity_xy = Eigen::Vector2d::Zero();  // m/s, x and y of the frame
  uint16_t label = 0;  // SemanticKITTI static class id (10 car, 18 truck, 30 person, 31 ...)
  int track_id = -1;   // -1: not tracked
  double score = 1;    // confidence in [0, 1]; predictions are ranked by it
  int num_points = 0;  // LiDAR points inside (ground truth without points is not scored)
  bool moving = false; // attribute: the object moves at this time
};

}  // namespace unilips::core
