// StaticMapTiles::gatherVisible against the plain crop culled whole (cullCrop): the culled crop
// and the dense frame must be the same, point for point, while hidden blocks are skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "../support/pose.hpp"
#include "unilips/outputs/densify/dense_frame.hpp"

namespace {

using unilips::densify::cullCrop;
using unilips::densify::CulledCrop;
using unilips::densify::CullingConfig;
using unilips::densify::CullingRule;
using unilips::densify::DenseFrame;
using unilips::densify::DenseFrameConfig;
using unilips::densify::MapCrop;
using unilips::densify::PlacedObject;
using unilips::densify::RawScanBins;
using unilips::densify::SeenThroughConfig;
using unilips::densify::StaticMapTiles;

using unilips::test::pose;

// A street grid: ground every 0.4 m, and building blocks (facades every 0.3 m, 8-30 m tall)
// between 12 m wide streets along x and y every 60 m; label 40 ground, 50 building.
struct City {
  std::vector<Eigen::Vector3f> points;
  std::vector<uint16_t> labels;
};

City city() {
  City c;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> jitter(-0.05f, 0.05f), height(8.f, 30.f);
  const float half = 180.f;
  for (float x = -half; x < half; x += 0.4f)
    for (float y = -half; y < half; y += 0.4f) {
      c.points.emplace_back(x, y, jitter(rng));
      c.labels.push_back(40);
    }
  for (float bx = -half; bx < half; bx += 60.f)
    for (float by = -half; by < half; by += 60.f) {
      const float x0 = bx + 6.f, x1 = bx + 54.f, y0 = by + 6.f, y1 = by + 54.f, top = height(rng);
      for (float z = 0.f; z < top; z += 0.3f) {
        for (float x = x0; x < x1; x += 0.3f)
          for (float y : {y0, y1}) {
            c.points.emplace_back(x, y + jitter(rng), z);
            c.labels.push_back(50);
          }
        for (float y = y0; y < y1; y += 0.3f)
          for (float x : {x0, x1}) {
            c.points.emplace_back(x + jitter(rng), y, z);
            c.labels.push_back(50);
          }
      }
    }
  return c;
}

// A raw scan from pose T: the map points within 50 m, one in 7, in the sensor frame.
std::vector<Eigen::Vector3f> rawScan(const City& c, const Eigen::Isometry3d& T) {
  std::vector<Eigen::Vector3f> raw;
  const Eigen::Isometry3d T_lidar_world = T.inverse();
  for (std::size_t i = 0; i < c.points.size(); i += 7) {
    const Eigen::Vector3d q = T_lidar_world * c.points[i].cast<double>();
    if (q.norm() < 50.0) raw.push_back(q.cast<float>());
  }
  return raw;
}

TEST(HiddenBlocks, TheDenseFrameIsTheSameAsWithEveryMapPointCulled) {
  const City c = city();
  const StaticMapTiles map(c.points, c.labels);
  ASSERT_GT(map.blockCount(), 1000u);
  // In a street, at a crossing, off the grid's axes with a roll, at the map's edge.
  const std::vector<Eigen::Isometry3d> poses = {
      pose(0.0, 1.3, 1.8, 0.0, 0.0), pose(-60.2, -59.7, 1.8, 0.7, 0.03),
      pose(31.0, 0.4, 2.0, 2.9, -0.02), pose(175.0, 175.0, 1.7, -2.2, 0.0)};
  CullingConfig fixed;
  fixed.rule = CullingRule::fixed;
  CullingConfig zbuffer;
  zbuffer.rule = CullingRule::zbuffer;
  CullingConfig coarse;  // the paper's form with other bins and a steeper T(r)
  coarse.azimuth_bin_deg = 0.5;
  coarse.elevation_bin_deg = 0.35;
  coarse.alpha = 0.2;
  coarse.base_m = 0.3;
  PlacedObject car;  // a tracked object in front of the sensor
  car.label = 252;
  car.T_sensor_object.translation() = Eigen::Vector3d(8.0, -2.0, 0.0);
  for (float x = -2.f; x <= 2.f; x += 0.1f)
    for (float z = 0.f; z <= 1.5f; z += 0.1f) car.points_object.emplace_back(x, 0.9f, z);
  std::size_t crop_total = 0, visible_total = 0, seen_through_total = 0;
  for (const CullingConfig& culling : {CullingConfig{}, fixed, zbuffer, coarse}) {
    for (const Eigen::Isometry3d& T : poses) {
      SCOPED_TRACE(testing::Message() << "rule " << static_cast<int>(culling.rule) << " pose "
                                      << T.translation().transpose());
      const std::vector<Eigen::Vector3f> raw = rawScan(c, T);
      DenseFrameConfig config;
      config.culling = culling;
      config.skip_hidden_blocks = false;
      const DenseFrame all = densifyFrame(map, T, raw, {}, {}, {car}, config);
      config.skip_hidden_blocks = true;
      const DenseFrame fast = densifyFrame(map, T, raw, {}, {}, {car}, config);
      ASSERT_EQ(fast.points.size(), all.points.size());
      EXPECT_TRUE(fast.points == all.points);
      EXPECT_TRUE(fast.labels == all.labels);
      EXPECT_TRUE(fast.source == all.source);

      // The culled crop itself, and the occluders' mask.
      const MapCrop crop = map.gather(T, config.max_range_m);
      const CulledCrop want = cullCrop(crop, raw, culling);
      const CulledCrop got = map.gatherVisible(T, config.max_range_m, raw, culling);
      EXPECT_EQ(got.map.indices, want.map.indices);
      EXPECT_TRUE(got.map.points_sensor == want.map.points_sensor);
      EXPECT_EQ(got.map.labels, want.map.labels);
      EXPECT_EQ(got.occluder_visible, want.occluder_visible);
      // Appended straight into a caller's buffers: what they held stays in front, untouched.
      std::vector<Eigen::Vector3f> points(3, Eigen::Vector3f(1.f, 2.f, 3.f));
      std::vector<uint16_t> labels(3, 7), no_labels(2, 9);
      std::vector<uint8_t> mask(5, 1);
      map.gatherVisible(T, config.max_range_m, raw, culling, nullptr, points, &labels, mask);
      ASSERT_EQ(points.size(), 3 + want.map.points_sensor.size());
      EXPECT_TRUE(std::equal(points.begin() + 3, points.end(), want.map.points_sensor.begin()));
      EXPECT_TRUE(std::all_of(points.begin(), points.begin() + 3, [](const Eigen::Vector3f& p) {
        return p == Eigen::Vector3f(1.f, 2.f, 3.f);
      }));
      EXPECT_EQ(labels, [&] {
        std::vector<uint16_t> l(3, 7);
        l.insert(l.end(), want.map.labels.begin(), want.map.labels.end());
        return l;
      }());
      EXPECT_EQ(mask, want.occluder_visible);
      points.resize(1);
      map.gatherVisible(T, config.max_range_m, raw, culling, nullptr, points, nullptr, mask);
      EXPECT_EQ(points.size(), 1 + want.map.points_sensor.size());
      EXPECT_EQ(no_labels, std::vector<uint16_t>(2, 9));
      // With the raw scan's free space, tested from the culling's bins on one path and from
      // the points on the other.
      const RawScanBins free_space(raw, SeenThroughConfig{}, culling);
      const CulledCrop want_free = cullCrop(crop, raw, culling, &free_space);
      const CulledCrop got_free =
          map.gatherVisible(T, config.max_range_m, raw, culling, &free_space);
      EXPECT_EQ(got_free.map.indices, want_free.map.indices);
      EXPECT_TRUE(got_free.map.points_sensor == want_free.map.points_sensor);
      EXPECT_LE(want_free.map.indices.size(), want.map.indices.size());
      seen_through_total += want.map.indices.size() - want_free.map.indices.size();
      crop_total += crop.indices.size();
      visible_total += want.map.indices.size();
    }
  }
  EXPECT_GT(seen_through_total, 0u);  // the free-space path was exercised
  // Most of the city lies behind the facades nearest to the sensor (what makes skipping pay).
  EXPECT_LT(static_cast<double>(visible_total), 0.3 * static_cast<double>(crop_total))
      << visible_total << " of " << crop_total;
}

TEST(HiddenBlocks, WithoutCullingNothingIsLeftOut) {
  const City c = city();
  const StaticMapTiles map(c.points, c.labels);
  const Eigen::Isometry3d T = pose(0.0, 1.3, 1.8, 0.0, 0.0);
  CullingConfig none;
  none.rule = CullingRule::none;
  const CulledCrop all = map.gatherVisible(T, 250.0, rawScan(c, T), none);
  EXPECT_EQ(all.map.indices, map.gather(T, 250.0).indices);
  EXPECT_EQ(std::count(all.occluder_visible.begin(), all.occluder_visible.end(), 1),
            static_cast<std::ptrdiff_t>(rawScan(c, T).size()));
  // Appended after what the caller's buffer holds, on this path too.
  std::vector<Eigen::Vector3f> points(2, Eigen::Vector3f(1.f, 2.f, 3.f));
  std::vector<uint8_t> mask;
  map.gatherVisible(T, 250.0, rawScan(c, T), none, nullptr, points, nullptr, mask);
  EXPECT_EQ(points.size(), 2 + all.map.points_sensor.size());
  EXPECT_TRUE(std::equal(points.begin() + 2, points.end(), all.map.points_sensor.begin()));
  EXPECT_EQ(mask, all.occluder_visible);
  CullingConfig bad;
  bad.azimuth_bin_deg = 0.0;
  EXPECT_THROW(map.gatherVisible(T, 250.0, {}, bad), std::invalid_argument);
}

}  // namespace
