// detail::reachedBins / boxReach: every point of a box falls, by binOf, in the span of bins the
// box is said to reach, for boxes of every shape, distance and height around a tilted sensor;
// and the box's half widths make the span of a flat or grazing block far narrower than its
// bounding sphere's.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "../support/pose.hpp"
#include "unilips/outputs/densify/block_bins.hpp"

namespace {

using unilips::densify::CullingConfig;
using unilips::densify::detail::BinGrid;
using unilips::densify::detail::BinSpan;
using unilips::densify::detail::boxReach;
using unilips::densify::detail::Reach;
using unilips::densify::detail::reachedBins;
using unilips::test::pose;

bool inSpan(const BinGrid& grid, const BinSpan& s, uint32_t bin) {
  const long row = bin / grid.cols, col = bin % grid.cols;
  const long offset = ((col - s.col_lo) % grid.cols + grid.cols) % grid.cols;
  return row >= s.row_lo && row <= s.row_hi && offset <= s.col_hi - s.col_lo;
}

TEST(BlockBins, EveryPointOfABoxFallsInTheBinsItReaches) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  CullingConfig coarse;
  coarse.azimuth_bin_deg = 0.5;
  coarse.elevation_bin_deg = 0.35;
  for (const CullingConfig& config : {CullingConfig{}, coarse}) {
    const BinGrid grid(config);
    std::size_t tested = 0, points = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      // A sensor far from the origin (float map coordinates: 1 km, or 20 km, where a float
      // step is 2 mm), tilted; a box around it.
      const double far = trial % 2 == 0 ? 1000.0 : 20000.0;
      const Eigen::Isometry3d T = pose(far * unit(rng), -0.7 * far * unit(rng), 2.0,
                                       6.3 * unit(rng), 0.1 * (unit(rng) - 0.5));
      const double distance = 3.0 + 247.0 * unit(rng) * unit(rng), bearing = 6.3 * unit(rng);
      const Eigen::Vector3d half(0.02 + unit(rng), 0.02 + unit(rng),
                                 trial % 3 == 0 ? 0.05 : 0.02 + unit(rng));
      const Eigen::Vector3d centre_world =
          T.translation() + Eigen::Vector3d(distance * std::cos(bearing),
                                            distance * std::sin(bearing), 25.0 * unit(rng) - 4.0);
      // Its points, stored as the map stores them (float, world): corners, edge and face
      // points, and some inside.
      std::vector<Eigen::Vector3f> box;
      for (int k = 0; k < 27; ++k) {
        const Eigen::Vector3d s(k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1);
        box.push_back((centre_world + s.cwiseProduct(half)).cast<float>());
      }
      for (int k = 0; k < 40; ++k)
        box.push_back(
            (centre_world + Eigen::Vector3d(2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1)
                                .cwiseProduct(half))
                .cast<float>());
      // The centre, radius and half sides as StaticMapTiles computes them (margins included).
      Eigen::Vector3f lo = box[0], hi = box[0];
      for (const auto& p : box) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      const Eigen::Vector3d centre = 0.5 * (lo.cast<double>() + hi.cast<double>());
      double radius = 0;
      for (const auto& p : box) radius = std::max(radius, (p.cast<double>() - centre).norm());
      const double margin = 1e-4 + 1.2e-7 * centre.cwiseAbs().maxCoeff();
      radius = radius * (1 + 1e-6) + margin;
      const Eigen::Vector3d half_sides =
          (0.5 * (hi.cast<double>() - lo.cast<double>()) * (1 + 1e-6)).array() + margin;
      const Eigen::Matrix3d R_lidar_world = T.rotation().transpose();
      const Eigen::Vector3d c =
          R_lidar_world * (centre.cast<float>().cast<double>() - T.translation());
      const BinSpan span = reachedBins(grid, c, boxReach(c, radius, half_sides, T.rotation()));
      if (span.empty()) continue;
      ++tested;
      for (const auto& p : box) {
        // The sensor-frame point as the dense frame computes it: in double, then float.
        const Eigen::Vector3f q =
            (R_lidar_world * (p.cast<double>() - T.translation())).cast<float>();
        ASSERT_TRUE(inSpan(grid, span, grid.binOf(q)))
            << "trial " << trial << " point " << q.transpose() << " span cols " << span.col_lo
            << ".." << span.col_hi << " rows " << span.row_lo << ".." << span.row_hi;
        ++points;
      }
    }
    EXPECT_GT(tested, 2500u);  // few boxes are too near the sensor to bound
    EXPECT_GT(points, 150000u);
  }
}

TEST(BlockBins, AFlatOrGrazingBlockReachesFarFewerBinsThanItsSphere) {
  const BinGrid grid{CullingConfig{}};
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  const auto rows = [](const BinSpan& s) { return s.row_hi - s.row_lo + 1; };
  const auto cols = [](const BinSpan& s) { return s.col_hi - s.col_lo + 1; };
  // A 2 x 2 m patch of road, 10 cm thick, 30 m ahead and 1.8 m below the sensor: its points
  // span 3.23 .. 3.65 deg below the horizon, 3 bins of 0.2 deg; its sphere, +-2.7 deg.
  const Eigen::Vector3d road(30.0, 0.0, -1.8), road_half(1.0, 1.0, 0.05);
  const double road_radius = road_half.norm();
  const BinSpan flat = reachedBins(grid, road, boxReach(road, road_radius, road_half, level));
  const BinSpan ball =
      reachedBins(grid, road, Reach{road_radius, road_radius, road_radius, road_radius});
  ASSERT_FALSE(flat.empty());
  EXPECT_LE(rows(flat), 4);
  EXPECT_GE(rows(ball), 26);
  EXPECT_LE(cols(flat), cols(ball));
  // A wall along the road, 2 m long and 20 cm thick, 30 m ahead and 10 m to the side: seen at
  // 18 deg to its face, it is 0.41 m wide across the line of sight, not the sphere's 1.42 m.
  const Eigen::Vector3d wall(30.0, 10.0, 0.0), wall_half(1.0, 0.1, 1.0);
  const double wall_radius = wall_half.norm();
  const BinSpan thin = reachedBins(grid, wall, boxReach(wall, wall_radius, wall_half, level));
  const BinSpan round =
      reachedBins(grid, wall, Reach{wall_radius, wall_radius, wall_radius, wall_radius});
  ASSERT_FALSE(thin.empty());
  EXPECT_LT(2 * cols(thin), cols(round) + 2);
  EXPECT_LE(rows(thin), rows(round));
  // Too near to bound: within 1.01 radii of the z axis, or 2 radii of the sensor.
  EXPECT_TRUE(reachedBins(grid, {0.5, 0.0, 10.0}, Reach{1.0, 1.0, 1.0, 1.0}).empty());
  EXPECT_TRUE(reachedBins(grid, {1.5, 0.0, 0.0}, Reach{1.0, 1.0, 1.0, 1.0}).empty());
}

}  // namespace
