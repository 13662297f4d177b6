#include <gtest/gtest.h>

#include "unilips/core/camera.hpp"

using namespace unilips::core;

namespace {
Camera kittiLikeCamera() {
  Camera c;
  c.P << 721.5377, 0, 609.5593, 44.85728, 0, 721.5377, 172.854, 0.2163791, 0, 0, 1, 0.002745884;
  c.width = 1242;
  c.height = 375;
  // LiDAR x forward, y left, z up -> camera x right, y down, z forward.
  c.T_cam_lidar.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.T_cam_lidar.translation() << 0, -0.08, -0.27;
  return c;
}
}  // namespace

TEST(Camera, ProjectsAndRejects) {
  const Camera c = kittiLikeCamera();
  const auto px = c.project({20, 0, 0});
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->depth, 20 - 0.27 + 0.002745884, 1e-9);
  EXPECT_FALSE(c.project({-20, 0, 0}));  // behind the camera
  EXPECT_FALSE(c.project({5, 20, 0}));   // outside the image
}

TEST(Camera, RayThroughPixelHitsTheProjectedPoint) {
  const Camera c = kittiLikeCamera();
  const Eigen::Vector3d p_lidar(15, 3, -1.2);
  const auto px = c.project(p_lidar);
  ASSERT_TRUE(px);
  const Eigen::Vector3d p_cam = c.T_cam_lidar * p_lidar;
  const Eigen::Vector3d o = c.opticalCentre();
  const Eigen::Vector3d d = c.rayThrough(px->u, px->v);
  // The point lies on the ray o + s d.
  const Eigen::Vector3d rel = p_cam - o;
  EXPECT_NEAR((rel - rel.dot(d) * d).norm(), 0, 1e-9);
}
