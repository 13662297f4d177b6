// Map-level free-space cleaning: what later scans saw through goes, what they saw stays.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "unilips/dynamics/range_image.hpp"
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

// The cleaning equals the plain loop (every tested scan against every non-ground map point),
// here with map points spread over many tiles, some beyond the range band of some scans.
TEST(FreeSpace, EqualsThePlainLoop) {
  std::vector<std::vector<Eigen::Vector3f>> scans;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<Eigen::Vector3f> far_wall;  // a wall 45 m ahead: the band's far end is seen through
  for (float y = -12; y <= 12; y += 0.1f)
    for (float z = -1.5f; z <= 3; z += 0.1f) far_wall.emplace_back(45.f, y, z);
  for (int s = 0; s < 7; ++s) {
    scans.push_back(far_wall);
    poses.emplace_back(Eigen::Translation3d(5.0 * s, 0.1 * s, 0));
  }
  mapping::StaticMap map;  // x in -20..100 m: tiles beyond the 40 m band of some scans
  for (int k = 0; k < 30000; ++k) {
    const float f = static_cast<float>(k);
    map.points.emplace_back(std::fmod(37.1f * f, 120.f) - 20.f, std::fmod(13.3f * f, 12.f) - 6.f,
                            std::fmod(0.71f * f, 4.f) - 1.7f);
    map.observations.push_back(1 + k % 5);
  }
  mapping::FreeSpaceConfig cfg;
  cfg.max_range_m = 40.f;
  const mapping::StaticMap before = map;
  const auto r = mapping::removeSeenThrough(map, core::BorrowedScans(scans), poses, cfg);
  // The plain loop.
  std::map<std::pair<int, int>, float> lowest;
  auto cell = [&](const Eigen::Vector3f& p) {
    return std::make_pair(static_cast<int>(std::floor(p.x() / cfg.ground_cell_m)),
                          static_cast<int>(std::floor(p.y() / cfg.ground_cell_m)));
  };
  for (const auto& p : before.points) {
    auto [it, fresh] = lowest.try_emplace(cell(p), p.z());
    if (!fresh) it->second = std::min(it->second, p.z());
  }
  dynamics::RangeImageConfig ric;
  ric.res_deg = cfg.range_image_res_deg;
  ric.neighbourhood_px = cfg.range_image_neighbourhood_px;
  std::vector<int> conflicts(before.points.size(), 0);
  std::vector<uint8_t> ground(before.points.size(), 0);
  for (std::size_t i = 0; i < before.points.size(); ++i) {
    const auto [x, y] = cell(before.points[i]);
    float floor = std::numeric_limits<float>::max();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = lowest.find({x + dx, y + dy});
        if (it != lowest.end()) floor = std::min(floor, it->second);
      }
    ground[i] = before.points[i].z() <= floor + cfg.ground_height_m;
  }
  for (std::size_t s = 0; s < scans.size(); s += cfg.scan_stride) {
    core::PointCloud cloud;
    cloud.xyz = scans[s];
    const auto image = dynamics::buildRangeImage(cloud, ric);
    const Eigen::Isometry3f T = poses[s].inverse().cast<float>();
    for (std::size_t i = 0; i < before.points.size(); ++i) {
      if (ground[i]) continue;
      const Eigen::Vector3f p = T * before.points[i];
      const float r2 = p.squaredNorm();
      if (r2 < cfg.min_range_m * cfg.min_range_m || r2 > cfg.max_range_m * cfg.max_range_m)
        continue;
      const float range = std::sqrt(r2);
      if (image.at(p) > range + cfg.margin_m + cfg.margin_per_m * range) ++conflicts[i];
    }
  }
  std::vector<Eigen::Vector3f> kept;
  std::size_t tested = 0;
  for (std::size_t i = 0; i < before.points.size(); ++i) {
    tested += !ground[i];
    if (!(conflicts[i] >= cfg.min_conflicts &&
          conflicts[i] * cfg.scan_stride >= cfg.conflict_ratio * before.observations[i]))
      kept.push_back(before.points[i]);
  }
  EXPECT_GT(r.removed, 0u);
  EXPECT_LT(r.removed, before.points.size() / 2);
  EXPECT_EQ(r.tested, tested);
  EXPECT_EQ(map.points, kept);
}
