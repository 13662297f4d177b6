#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "../support/pose.hpp"
#include "unilips/outputs/densify/dense_frame.hpp"

namespace {

using unilips::densify::DenseFrame;
using unilips::densify::DenseFrameConfig;
using unilips::densify::DenseFrameWorkspace;
using unilips::densify::densifyFrame;
using unilips::densify::MapCrop;
using unilips::densify::PlacedObject;
using unilips::densify::PointSource;
using unilips::densify::StaticMapTiles;

constexpr double kPi = 3.14159265358979323846;

using unilips::test::pose;

TEST(DenseFrameTiles, GatherEqualsABruteForceRangeCrop) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> xy(-600.f, 600.f), z(-10.f, 40.f);
  std::vector<Eigen::Vector3f> world(200000);
  std::vector<uint16_t> labels(world.size());
  for (std::size_t i = 0; i < world.size(); ++i) {
    world[i] = Eigen::Vector3f(xy(rng), xy(rng), z(rng));
    labels[i] = static_cast<uint16_t>(i % 300);
  }
  const std::vector<Eigen::Isometry3d> poses = {
      pose(0, 0, 0, 0, 0), pose(-413.7, 250.2, 3.5, 1.1, 0.05), pose(575, -590, -2, -2.5, 0),
      pose(25.0, -50.0, 1.0, 0.3, -0.02)};  // the last sits on tile corners
  for (double tile_m : {7.0, 25.0, 5000.0}) {
    const StaticMapTiles map(world, labels, tile_m);
    ASSERT_EQ(map.size(), world.size());
    for (const Eigen::Isometry3d& T : poses) {
      for (double range : {0.0, 40.0, 250.0}) {
        SCOPED_TRACE(testing::Message() << "tile " << tile_m << " range " << range);
        std::vector<uint32_t> expected;
        const Eigen::Vector3d t = T.translation();
        for (std::size_t i = 0; i < world.size(); ++i)
          if ((world[i].cast<double>() - t).squaredNorm() <= range * range)
            expected.push_back(static_cast<uint32_t>(i));
        const MapCrop crop = map.gather(T, range);
        ASSERT_EQ(crop.points_sensor.size(), crop.indices.size());
        ASSERT_EQ(crop.labels.size(), crop.indices.size());
        std::vector<uint32_t> got = crop.indices;
        std::sort(got.begin(), got.end());
        EXPECT_EQ(got, expected);
        const Eigen::Isometry3d T_lidar_world = T.inverse();
        for (std::size_t k = 0; k < crop.indices.size(); ++k) {
          const uint32_t i = crop.indices[k];
          const Eigen::Vector3d want = T_lidar_world * world[i].cast<double>();
          EXPECT_LT((crop.points_sensor[k].cast<double>() - want).norm(), 1e-4);
          EXPECT_EQ(crop.labels[k], labels[i]);
        }
      }
    }
  }
}

// The crop's order: by tile (x, then y, of the tile_m squares), then by block inside the tile
// (column, row of the 2 m squares, then the 2 m height layer), then by index.
TEST(DenseFrameTiles, GatherOrdersByTileThenBlockThenIndex) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> xy(-60.f, 60.f), z(-6.f, 6.f);
  std::vector<Eigen::Vector3f> world(20000);
  for (auto& p : world) p = Eigen::Vector3f(xy(rng), xy(rng), z(rng));
  for (std::size_t i = 0; i < 2000; ++i) world.push_back(world[i]);  // ties in every key
  const double tile = 25.0, block = 2.0;
  const StaticMapTiles map(world, {}, tile, block);
  const auto key = [&](uint32_t i) {
    const Eigen::Vector3d p = world[i].cast<double>();
    const double ix = std::floor(p.x() / tile), iy = std::floor(p.y() / tile);
    const auto local = [&](double v, double i0) {
      return std::clamp(std::floor((v - i0 * tile) / block), 0.0, 12.0);  // 13 blocks a side
    };
    return std::make_tuple(ix, iy, local(p.x(), ix), local(p.y(), iy), std::floor(p.z() / block),
                           i);
  };
  std::vector<uint32_t> want(world.size());
  for (std::size_t i = 0; i < want.size(); ++i) want[i] = static_cast<uint32_t>(i);
  std::sort(want.begin(), want.end(), [&](uint32_t a, uint32_t b) { return key(a) < key(b); });
  EXPECT_EQ(map.gather(Eigen::Isometry3d::Identity(), 1000.0).indices, want);
  EXPECT_EQ(map.tileCount(), 36u);  // x and y in [-60, 60): 6 tiles a side
}

// A keep mask gives the map of the kept points alone (the same crops, blocks and culling),
// with indices into the points as given.
TEST(DenseFrameTiles, AKeepMaskGivesTheMapOfTheKeptPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> xy(-300.f, 300.f), z(-5.f, 30.f);
  std::bernoulli_distribution keep_one(0.7);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> world(100000), kept_points;
  std::vector<uint16_t> labels(world.size()), kept_labels;
  std::vector<uint8_t> keep(world.size());
  std::vector<uint32_t> kept_index;
  for (std::size_t i = 0; i < world.size(); ++i) {
    world[i] =
        i % 997 == 0 ? Eigen::Vector3f(nan, 0.f, 0.f) : Eigen::Vector3f(xy(rng), xy(rng), z(rng));
    labels[i] = static_cast<uint16_t>(i % 300);
    keep[i] = keep_one(rng) ? 1 : 0;
    if (!keep[i]) continue;
    kept_points.push_back(world[i]);
    kept_labels.push_back(labels[i]);
    kept_index.push_back(static_cast<uint32_t>(i));
  }
  for (double tile_m : {7.0, 25.0}) {
    const StaticMapTiles masked(world, labels, keep, tile_m);
    const StaticMapTiles copied(kept_points, kept_labels, tile_m);
    ASSERT_EQ(masked.size(), copied.size());
    EXPECT_LT(masked.size(), kept_points.size());  // the kept non-finite points are left out
    EXPECT_EQ(masked.tileCount(), copied.tileCount());
    EXPECT_EQ(masked.blockCount(), copied.blockCount());
    for (const Eigen::Isometry3d& T : {pose(0, 0, 1.8, 0, 0), pose(-210.5, 130.2, 2, 2.2, 0.03)}) {
      const MapCrop a = masked.gather(T, 250.0), b = copied.gather(T, 250.0);
      EXPECT_TRUE(a.points_sensor == b.points_sensor);
      EXPECT_EQ(a.labels, b.labels);
      ASSERT_EQ(a.indices.size(), b.indices.size());
      for (std::size_t k = 0; k < a.indices.size(); ++k)
        ASSERT_EQ(a.indices[k], kept_index[b.indices[k]]);
      const std::vector<Eigen::Vector3f> occluders(
          b.points_sensor.begin(), b.points_sensor.begin() + b.points_sensor.size() / 9);
      const auto va = masked.gatherVisible(T, 250.0, occluders, {});
      const auto vb = copied.gatherVisible(T, 250.0, occluders, {});
      EXPECT_TRUE(va.map.points_sensor == vb.map.points_sensor);
      EXPECT_EQ(va.occluder_visible, vb.occluder_visible);
    }
  }
  const StaticMapTiles all(world, labels, std::vector<uint8_t>{});  // empty: every point
  EXPECT_EQ(all.size(), StaticMapTiles(world, labels).size());
  EXPECT_THROW(StaticMapTiles(world, labels, std::vector<uint8_t>(3, 1)), std::invalid_argument);
}

TEST(DenseFrameTiles, DropsNonFinitePointsAndChecksItsInput) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const StaticMapTiles map({{1.f, 0.f, 0.f}, {nan, 0.f, 0.f}, {2.f, 0.f, 0.f}}, {5, 6, 7});
  EXPECT_EQ(map.size(), 2u);
  const MapCrop crop = map.gather(Eigen::Isometry3d::Identity(), 10.0);
  EXPECT_EQ(crop.indices, (std::vector<uint32_t>{0, 2}));
  EXPECT_EQ(crop.labels, (std::vector<uint16_t>{5, 7}));
  EXPECT_THROW(StaticMapTiles({{1.f, 0.f, 0.f}}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(StaticMapTiles({{1.f, 0.f, 0.f}}, {}, 0.0), std::invalid_argument);
}

// Direction at the centre of spherical bin (col, row) of the default 0.2 x 0.2 deg grid: bin
// borders are 0.1 deg away, so the expected culling below is exact, not up to quantisation.
Eigen::Vector3d binCentre(int col, int row) {
  const double step = 0.2 * kPi / 180.0;
  const double az = -kPi + (col + 0.5) * step, el = -0.5 * kPi + (row + 0.5) * step;
  return Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
}

constexpr int kCol0 = 900, kRow0 = 440;  // just left of straight ahead, just below the horizon

// Sensor-frame scene on a 40 x 20 block of bins (columns c = kCol0 + 0..39):
//  raw scan: c < 10 at 15 m; map: every c at 30 m, plus copies of the raw points at 15 m and one
//  point at 300 m (beyond max_range); object (its frame = the sensor frame shifted by 2 m along
//  x): 10 <= c < 20 at 20 m (in front of the map) and c < 5 at 25 m (behind the raw scan).
struct Scene {
  std::vector<Eigen::Vector3f> raw, map_sensor;
  std::vector<float> raw_intensity;
  std::vector<uint16_t> raw_labels, map_labels;
  PlacedObject object;
};

Scene scene() {
  Scene s;
  s.object.label = 252;
  s.object.T_sensor_object = Eigen::Isometry3d::Identity();
  s.object.T_sensor_object.translation() = Eigen::Vector3d(2.0, 0.0, 0.0);
  for (int c = 0; c < 40; ++c) {
    for (int r = 0; r < 20; ++r) {
      const Eigen::Vector3d d = binCentre(kCol0 + c, kRow0 + r);
      if (c < 10) {
        s.raw.push_back((15.0 * d).cast<float>());
        s.raw_intensity.push_back(0.5f + 0.01f * static_cast<float>(c));
        s.raw_labels.push_back(50);
        s.map_sensor.push_back((15.0 * d).cast<float>());
        s.map_labels.push_back(50);
      }
      s.map_sensor.push_back((30.0 * d).cast<float>());
      s.map_labels.push_back(70);
      if (c >= 10 && c < 20)
        s.object.points_object.push_back((20.0 * d).cast<float>() - Eigen::Vector3f(2.f, 0.f, 0.f));
      if (c < 5)
        s.object.points_object.push_back((25.0 * d).cast<float>() - Eigen::Vector3f(2.f, 0.f, 0.f));
    }
  }
  s.map_sensor.push_back((300.0 * binCentre(kCol0 + 30, kRow0)).cast<float>());
  s.map_labels.push_back(80);
  return s;
}

// The scene's map placed in the world by the sensor pose T_world_lidar.
StaticMapTiles worldMap(const Scene& s, const Eigen::Isometry3d& T_world_lidar) {
  std::vector<Eigen::Vector3f> map_world;
  for (const Eigen::Vector3f& p : s.map_sensor)
    map_world.push_back((T_world_lidar * p.cast<double>()).cast<float>());
  return StaticMapTiles(map_world, s.map_labels);
}

TEST(DenseFrame, KeepsRawCullsWhatIsBehindAndPlacesObjectsByTheirPose) {
  const Scene s = scene();
  const Eigen::Isometry3d T_world_lidar = pose(1000.3, -520.7, 12.1, 0.65, 0.02);
  const StaticMapTiles map = worldMap(s, T_world_lidar);
  const DenseFrame f = densifyFrame(map, T_world_lidar, s.raw, s.raw_intensity, s.raw_labels,
                                    {s.object}, DenseFrameConfig{});
  ASSERT_EQ(f.intensity.size(), f.points.size());
  ASSERT_EQ(f.labels.size(), f.points.size());
  ASSERT_EQ(f.source.size(), f.points.size());

  // Raw first, unchanged.
  ASSERT_GE(f.points.size(), s.raw.size());
  for (std::size_t i = 0; i < s.raw.size(); ++i) {
    EXPECT_EQ(f.points[i], s.raw[i]);
    EXPECT_EQ(f.intensity[i], s.raw_intensity[i]);
    EXPECT_EQ(f.labels[i], s.raw_labels[i]);
    EXPECT_EQ(f.source[i], static_cast<uint8_t>(PointSource::raw));
  }
  // Map: the 15 m copies of the raw points (200) and the 30 m points of columns 20..39 (400);
  // columns 0..9 are behind the raw scan, 10..19 behind the object; 300 m is out of range.
  // Object: columns 10..19 at 20 m (200); its 25 m points behind the raw scan are culled.
  std::size_t map15 = 0, map30 = 0, object = 0;
  for (std::size_t i = s.raw.size(); i < f.points.size(); ++i) {
    const double r = f.points[i].cast<double>().norm();
    EXPECT_EQ(f.intensity[i], 0.f);
    if (f.source[i] == static_cast<uint8_t>(PointSource::map)) {
      ASSERT_TRUE(std::abs(r - 15.0) < 1e-3 || std::abs(r - 30.0) < 1e-3) << r;
      if (r < 20) {
        ++map15;
        EXPECT_EQ(f.labels[i], 50);
      } else {
        ++map30;
        EXPECT_EQ(f.labels[i], 70);
        const Eigen::Vector3d d = f.points[i].cast<double>() / r;
        const double az = std::atan2(d.y(), d.x());
        EXPECT_GE(az, -kPi + (kCol0 + 20) * 0.2 * kPi / 180.0);  // column >= 20
      }
    } else {
      ASSERT_EQ(f.source[i], static_cast<uint8_t>(PointSource::object));
      ++object;
      EXPECT_EQ(f.labels[i], 252);
      EXPECT_NEAR(r, 20.0, 1e-4);  // object frame + 2 m along x = back on its 20 m shell
    }
  }
  EXPECT_EQ(map15, 200u);
  EXPECT_EQ(map30, 400u);
  EXPECT_EQ(object, 200u);
}

// One workspace and one output reused over frames of different sizes and settings give every
// frame exactly as a fresh call does: nothing of the frame before is left over.
TEST(DenseFrame, AReusedWorkspaceGivesTheFramesOfFreshCalls) {
  const Scene s = scene();
  const Eigen::Isometry3d T = pose(1000.3, -520.7, 12.1, 0.65, 0.02);
  const StaticMapTiles map = worldMap(s, T);
  DenseFrameConfig culled, none, every_block, coarse_free_space, no_free_space, points_only;
  points_only.points_only = true;
  none.culling.rule = unilips::densify::CullingRule::none;
  every_block.skip_hidden_blocks = false;
  coarse_free_space.seen_through.azimuth_bin_deg = 2.0;
  no_free_space.seen_through.enabled = false;
  const std::vector<Eigen::Vector3f> few(s.raw.begin(), s.raw.begin() + 50);
  const std::vector<float> no_intensity;
  const std::vector<uint16_t> no_labels;
  struct Case {
    const std::vector<Eigen::Vector3f>& raw;
    const std::vector<float>& intensity;
    const std::vector<uint16_t>& labels;
    std::vector<PlacedObject> objects;
    const DenseFrameConfig& config;
  };
  const Case cases[] = {{s.raw, s.raw_intensity, s.raw_labels, {s.object}, culled},
                        {few, no_intensity, no_labels, {}, none},
                        {s.raw, s.raw_intensity, s.raw_labels, {s.object}, every_block},
                        {few, no_intensity, no_labels, {s.object}, culled},
                        {s.raw, s.raw_intensity, s.raw_labels, {s.object}, coarse_free_space},
                        {s.raw, s.raw_intensity, s.raw_labels, {s.object}, no_free_space},
                        {s.raw, s.raw_intensity, s.raw_labels, {s.object}, points_only},
                        {s.raw, s.raw_intensity, s.raw_labels, {s.object}, culled}};
  DenseFrameWorkspace work;
  DenseFrame out;
  std::vector<std::size_t> sizes;
  for (const Case& c : cases) {
    densifyFrame(map, T, c.raw, c.intensity, c.labels, c.objects, c.config, work, out);
    const DenseFrame fresh =
        densifyFrame(map, T, c.raw, c.intensity, c.labels, c.objects, c.config);
    EXPECT_EQ(out.points, fresh.points);
    if (c.config.points_only) {  // the same points as the full frame, nothing else
      EXPECT_EQ(out.points,
                densifyFrame(map, T, c.raw, c.intensity, c.labels, c.objects, culled).points);
      EXPECT_TRUE(out.intensity.empty() && out.labels.empty() && out.source.empty());
    }
    EXPECT_EQ(out.intensity, fresh.intensity);
    EXPECT_EQ(out.labels, fresh.labels);
    EXPECT_EQ(out.source, fresh.source);
    sizes.push_back(out.points.size());
  }
  EXPECT_GT(sizes[1], sizes[0]);  // the buffers grow, then shrink: 1000, 1050, 1000, 850 points
  EXPECT_LT(sizes[3], sizes[2]);
}

// An object's points held elsewhere (PlacedObject::points_shared, e.g. a track's cloud less
// this frame's part) count as if they followed points_object in the object's own vector.
TEST(DenseFrame, SharedObjectPointsFollowTheObjectsOwn) {
  const Scene s = scene();
  const Eigen::Isometry3d T = pose(1000.3, -520.7, 12.1, 0.65, 0.02);
  const StaticMapTiles map = worldMap(s, T);
  const std::vector<Eigen::Vector3f>& all = s.object.points_object;
  ASSERT_GT(all.size(), 100u);
  PlacedObject split = s.object;  // 30 points of its own, the rest in two parts held elsewhere
  split.points_object.assign(all.begin(), all.begin() + 30);
  const std::span<const Eigen::Vector3f> rest(all);
  split.points_shared = {rest.subspan(30, 50), rest.subspan(80)};
  PlacedObject shared_only = s.object;
  shared_only.points_object.clear();
  shared_only.points_shared = {rest};
  DenseFrameConfig points_only;
  points_only.points_only = true;
  for (const DenseFrameConfig& config : {DenseFrameConfig{}, points_only}) {
    const DenseFrame want =
        densifyFrame(map, T, s.raw, s.raw_intensity, s.raw_labels, {s.object}, config);
    for (const PlacedObject& o : {split, shared_only}) {
      const DenseFrame got =
          densifyFrame(map, T, s.raw, s.raw_intensity, s.raw_labels, {o}, config);
      EXPECT_EQ(got.points, want.points);
      EXPECT_EQ(got.labels, want.labels);
      EXPECT_EQ(got.source, want.source);
    }
  }
  // The object is in the frame (its 200 visible points), so the test is not empty.
  const DenseFrame f =
      densifyFrame(map, T, s.raw, s.raw_intensity, s.raw_labels, {shared_only}, {});
  EXPECT_EQ(std::count(f.source.begin(), f.source.end(), static_cast<uint8_t>(PointSource::object)),
            200);
}

TEST(DenseFrame, WithoutCullingEverythingInRangeIsKept) {
  const Scene s = scene();
  const StaticMapTiles map(s.map_sensor, s.map_labels);
  DenseFrameConfig config;
  config.culling.rule = unilips::densify::CullingRule::none;
  const DenseFrame f =
      densifyFrame(map, Eigen::Isometry3d::Identity(), s.raw, {}, {}, {s.object}, config);
  // Every map point but the one at 300 m, every object point.
  EXPECT_EQ(f.points.size(),
            s.raw.size() + (s.map_sensor.size() - 1) + s.object.points_object.size());
  EXPECT_EQ(f.labels[0], 0);  // raw labels and intensities default to 0
  EXPECT_EQ(f.intensity[0], 0.f);
}

// A ghost in the map (8 m, in front of the raw returns at 15 m of columns 2..3) and object
// points placed in front of them (5 m, columns 5..6): the culling keeps both (they are nearest
// in their bins), the raw scan's free space drops both, and nothing else changes.
TEST(DenseFrame, PointsTheRawScanSawThroughAreDropped) {
  Scene s = scene();
  std::size_t ghosts = 0, placed_off = 0;
  for (int c = 2; c < 7; ++c)
    for (int r = 0; r < 20; ++r) {
      const Eigen::Vector3d d = binCentre(kCol0 + c, kRow0 + r);
      if (c < 4) {
        s.map_sensor.push_back((8.0 * d).cast<float>());
        s.map_labels.push_back(10);
        ++ghosts;
      } else if (c >= 5) {
        s.object.points_object.push_back((5.0 * d).cast<float>() - Eigen::Vector3f(2.f, 0.f, 0.f));
        ++placed_off;
      }
    }
  const StaticMapTiles map(s.map_sensor, s.map_labels);
  DenseFrameConfig off;
  off.seen_through.enabled = false;
  const auto count = [&](const DenseFrameConfig& config) {
    const DenseFrame f =
        densifyFrame(map, Eigen::Isometry3d::Identity(), s.raw, {}, {}, {s.object}, config);
    std::size_t ghost = 0, near_object = 0;
    for (std::size_t i = s.raw.size(); i < f.points.size(); ++i) {
      const double r = f.points[i].cast<double>().norm();
      ghost += f.source[i] == static_cast<uint8_t>(PointSource::map) && std::abs(r - 8.0) < 1e-3;
      near_object +=
          f.source[i] == static_cast<uint8_t>(PointSource::object) && std::abs(r - 5.0) < 1e-3;
    }
    return std::array<std::size_t, 3>{f.points.size(), ghost, near_object};
  };
  const auto with = count(DenseFrameConfig{}), without = count(off);
  EXPECT_EQ(without[1], ghosts);
  EXPECT_EQ(without[2], placed_off);
  EXPECT_EQ(with[1], 0u);
  EXPECT_EQ(with[2], 0u);
  // The object points leave before the culling, so the map's 15 m copies behind them (columns
  // 5..6) come back; the ghosts leave after it, so the copies behind them stay culled.
  EXPECT_EQ(with[0] + ghosts + placed_off, without[0] + 2 * 20);
}

TEST(DenseFrame, RejectsMismatchedRawAttributes) {
  const StaticMapTiles map({}, {});
  const std::vector<Eigen::Vector3f> raw = {{5.f, 0.f, 0.f}};
  EXPECT_THROW(densifyFrame(map, Eigen::Isometry3d::Identity(), raw, {1.f, 2.f}, {}, {}, {}),
               std::invalid_argument);
  EXPECT_THROW(densifyFrame(map, Eigen::Isometry3d::Identity(), raw, {}, {1, 2}, {}, {}),
               std::invalid_argument);
}

}  // namespace
