// Map-level free-space cleaning: what later scans saw through goes, what they saw stays.
#include <gtest/gtest.h>

#include "unilips/mapping/free_space.hpp"

using namespace unilips;

namespace {

// A scan from the origin: a dense wall at x = 20 m (y, z in +-5 m) and the ground 1.7 m below.
std::vector<Eigen::Vector3f> wallScan() {
  std::vector<Eigen::Vector3f> pts;
  for (float y = -5; y <= 5; y += 0.05f)
    for (float z = -1.5f; z <= 3; z += 0.05f) pts.emplace_back(20.f, y, z);
  for (float x = 3; x <= 19; x += 0.1f)
    for (float y = -3; y <= 3; y += 0.1f) pts.emplace_back(x, y, -1.7f);
  return pts;
}

}  // namespace

TEST(FreeSpace, RemovesWhatScansSawThroughKeepsWallAndGround) {
  // Four scans of an empty street; the map also holds a "car" point cloud at x = 10 m that one
  // scan saw (a mover f_mos missed): the other scans' rays passed through it to the wall.
  const std::vector<std::vector<Eigen::Vector3f>> scans(4, wallScan());
  const std::vector<Eigen::Isometry3d> poses(4, Eigen::Isometry3d::Identity());
  mapping::StaticMap map;
  for (const auto& p : wallScan()) {
    map.points.push_back(p);
    map.observations.push_back(4);
  }
  const std::size_t static_points = map.points.size();
  for (float y = -1; y <= 1; y += 0.1f)
    for (float z = -1.2f; z <= 0; z += 0.1f) {
      map.points.emplace_back(10.f, y, z);
      map.observations.push_back(1);
    }
  const std::size_t car_points = map.points.size() - static_points;
  mapping::FreeSpaceConfig cfg;
  cfg.scan_stride = 1;
  const auto r = mapping::removeSeenThrough(map, core::BorrowedScans(scans), poses, cfg);
  EXPECT_EQ(map.points.size(), static_points);  // exactly the car is gone
  EXPECT_EQ(r.removed, car_points);
  for (const auto& p : map.points) EXPECT_NE(p.x(), 10.f);
}
