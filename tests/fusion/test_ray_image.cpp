// The free-space test along the scan's rays: points in front of a return are seen through,
// points on the surface, behind it or on ground grazed by the rays are not.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "unilips/fusion/ray_image.hpp"

namespace unilips::fusion {
namespace {

constexpr float kDeg = 3.14159265358979f / 180.f;

// Rays every 0.2 deg in azimuth (+-20 deg) and 0.4 deg in elevation (-20 .. 0 deg) from a
// sensor 1.7 m above flat ground, ending on a wall x = 20 m or on the ground before it.
std::vector<Eigen::Vector3f> scanOfWallAndGround() {
  std::vector<Eigen::Vector3f> scan;
  for (float el = -20.f; el <= 0.f; el += 0.4f)
    for (float az = -20.f; az <= 20.f; az += 0.2f) {
      const Eigen::Vector3f v(std::cos(el * kDeg) * std::cos(az * kDeg),
                              std::cos(el * kDeg) * std::sin(az * kDeg), std::sin(el * kDeg));
      const float to_wall = 20.f / v.x();
      const float to_ground = v.z() < 0 ? 1.7f / -v.z() : 1e9f;
      scan.push_back(v * std::min(to_wall, to_ground));
    }
  return scan;
}

TEST(RayImage, InFrontOfAWallSeenThroughOnItOrBehindNot) {
  const RayImage image(scanOfWallAndGround(), {});
  // In free space in front of the wall, 0.5 m above the sensor's horizon ... below it.
  EXPECT_TRUE(image.seenThrough({10.f, 0.3f, -0.2f}));
  EXPECT_TRUE(image.seenThrough({15.f, -2.f, -0.5f}));
  // On the wall, and behind it.
  EXPECT_FALSE(image.seenThrough({20.f, 0.3f, -0.4f}));
  EXPECT_FALSE(image.seenThrough({25.f, 0.3f, -0.4f}));
  // Outside the scan's field of view.
  EXPECT_FALSE(image.seenThrough({0.f, 10.f, -0.5f}));
}

TEST(RayImage, GroundGrazedByTheRaysIsNotSeenThrough) {
  const RayImage image(scanOfWallAndGround(), {});
  int seen = 0, tested = 0;
  for (float x = 4.f; x < 19.f; x += 0.25f)
    for (float y = -1.f; y <= 1.f; y += 0.25f) {
      ++tested;
      seen += image.seenThrough({x, y, -1.7f});  // on the ground
    }
  EXPECT_EQ(seen, 0) << "of " << tested;
  // Without the grazing term (a 90 deg minimum), the same ground is "seen through".
  RayImageConfig no_grazing;
  no_grazing.min_grazing_deg = 89.f;
  const RayImage plain(scanOfWallAndGround(), no_grazing);
  int plain_seen = 0;
  for (float x = 4.f; x < 19.f; x += 0.25f) plain_seen += plain.seenThrough({x, 0.f, -1.65f});
  EXPECT_GE(plain_seen, 5);  // measured: 9 of 60
}

TEST(RayImage, EmptyScanSeesNothing) {
  const RayImage image({}, {});
  EXPECT_FALSE(image.seenThrough({10.f, 0.f, 0.f}));
}

}  // namespace
}  // namespace unilips::fusion
