#pragma once
// Pinhole camera on rectified images (KITTI convention): a LiDAR point p maps to the camera
// frame by T_cam_lidar (rectification included), then to pixels by the 3x4 projection P.
#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace unilips::core {

struct Pixel {
  double u = 0;      // column, pixels
  double v = 0;      // row, pixels
  double depth = 0;  // metres along the optical axis
};

struct Camera {
  std::string name;                                                     // e.g. "image_02"
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();  // rectified projection
  Eigen::Isometry3d T_cam_lidar = Eigen::Isometry3d::Identity();        // LiDAR -> camera
  int width = 0;                                                        // pixels
  int height = 0;                                                       // pixels

  Eigen::Matrix3d K() const { return P.leftCols<3>(); }
  // Projects a LiDAR-frame point. Empty when it lies behind min_depth_m or outside the image.
  std::optional<Pixel> project(const Eigen::Vector3d& p_lidar, double min_depth_m = 0.1) const;
  // Unit ray direction in the camera frame through pixel (u, v); rays start at opticalCentre().
  Eigen::Vector3d rayThrough(double u, double v) const;
  // Projection centre in the camera frame: P = K [I | -c], so c = -K^-1 P.col(3).
  Eigen::Vector3d opticalCentre() const;
};

}  // namespace unilips::core
