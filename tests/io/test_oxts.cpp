// OXTS records, the devkit pose convention, and the IMU samples built from them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "io_test_util.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/io/oxts.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;

TEST(Oxts, ReadsTheThirtyFields) {
  const OxtsRecord r = readOxtsFile(rawDrive() / "oxts/data/0000000000.txt");
  EXPECT_DOUBLE_EQ(r.lat, 49.013141872681);
  EXPECT_DOUBLE_EQ(r.lon, 8.4378138518088);
  EXPECT_DOUBLE_EQ(r.alt, 114.06644439697);
  EXPECT_DOUBLE_EQ(r.yaw, 1.8456953267949);
  EXPECT_DOUBLE_EQ(r.vf, 11.842084178285);
  EXPECT_DOUBLE_EQ(r.az, 9.663174859472);
  EXPECT_DOUBLE_EQ(r.wu, 0.006226415927148);
  EXPECT_DOUBLE_EQ(r.vel_accuracy, 0.031827660925679);
  EXPECT_EQ(r.navstat, 4);
  EXPECT_EQ(r.numsats, 8);
  EXPECT_EQ(r.posmode, 4);
  EXPECT_EQ(r.velmode, 4);
  EXPECT_EQ(r.orimode, 0);
  // Horizontal speed from vn/ve and vf/vl agree (both are over ground).
  EXPECT_NEAR(std::hypot(r.vn, r.ve), std::hypot(r.vf, r.vl), 0.05);
}

TEST(Oxts, AccelerationIncludesGravity) {
  for (int i = 0; i < 40; i += 13) {
    char name[32];
    std::snprintf(name, sizeof(name), "%010d.txt", i);
    const OxtsRecord r = readOxtsFile(rawDrive() / "oxts/data" / name);
    const core::ImuSample s = oxtsToImu(r, 1.5);
    EXPECT_EQ(s.t, 1.5);
    EXPECT_EQ(s.accel_m_s2, Eigen::Vector3d(r.ax, r.ay, r.az));
    EXPECT_EQ(s.gyro_rad_s, Eigen::Vector3d(r.wx, r.wy, r.wz));
    EXPECT_NEAR(s.accel_m_s2.norm(), 9.81, 0.3) << name;  // specific force on a level road
  }
}

TEST(Oxts, DevkitMercatorConvention) {
  OxtsRecord a, b;
  a.lat = 49.0;
  a.lon = 8.4;
  a.alt = 110;
  a.roll = 0.01;
  a.pitch = -0.02;
  a.yaw = 1.2;
  b = a;
  b.lat += 1e-4;  // about 11.1 m north
  b.lon += 1e-4;  // about 7.3 m east at 49 deg
  const std::vector<Eigen::Isometry3d> T = oxtsPoses({a, b});
  ASSERT_EQ(T.size(), 2u);
  const double R = 6378137.0, s = std::cos(49.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(T[0].translation().x(), s * R * 8.4 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_NEAR(T[0].translation().y(),
              s * R * std::log(std::tan((90.0 + 49.0) * std::numbers::pi / 360.0)), 1e-6);
  EXPECT_EQ(T[0].translation().z(), 110.0);
  const Eigen::Vector3d d = T[1].translation() - T[0].translation();
  EXPECT_NEAR(d.x(), R * 1e-4 * std::numbers::pi / 180.0 * s, 1e-3);
  EXPECT_NEAR(d.y(), R * 1e-4 * std::numbers::pi / 180.0, 0.01);  // Mercator: 1/cos * cos
  EXPECT_TRUE(T[0].linear().isApprox(
      core::fromRollPitchYaw(0.01, -0.02, 1.2, Eigen::Vector3d::Zero()).linear(), 1e-12));
  // Heading: yaw is measured from east, counter-clockwise: the body x axis points at yaw.
  const Eigen::Vector3d fwd = T[0].linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()), 1.2, 1e-3);
}

}  // namespace
}  // namespace unilips::io
