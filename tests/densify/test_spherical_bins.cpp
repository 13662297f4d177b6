// BinGrid::binsOf (vectorised, its own compile flags) against BinGrid::binOf point by point: the
// same bins for every finite point, at the seams of the grid too; a bin in range for the rest.
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

#include "unilips/outputs/densify/spherical_bins.hpp"

namespace {

using unilips::densify::CullingConfig;
using unilips::densify::detail::BinGrid;

TEST(SphericalBins, BinsOfGivesBinOfForEveryFinitePoint) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> wide(-250.f, 250.f), unit(-1.f, 1.f);
  std::vector<Eigen::Vector3f> points;
  for (int k = 0; k < 100000; ++k) points.emplace_back(wide(rng), wide(rng), 0.1f * wide(rng));
  for (int k = 0; k < 20000; ++k) points.emplace_back(unit(rng), unit(rng), unit(rng));
  // Seams: +-180 deg (y = +-0 behind the sensor), the poles, the axes, the origin, huge and
  // tiny coordinates.
  for (const float s : {1.f, -1.f, 1e-30f, -1e-30f, 1e30f, -1e30f})
    for (const float t : {0.f, -0.f, 1.f, -1.f})
      points.insert(points.end(), {{s, t, 0.f}, {t, s, 0.f}, {t, 0.f, s}, {s, t, s}});
  points.emplace_back(0.f, 0.f, 0.f);
  points.emplace_back(-5.f, -0.f, 1.f);
  for (const CullingConfig& c : {CullingConfig{}, [] {
                                   CullingConfig coarse;
                                   coarse.azimuth_bin_deg = 7.0;
                                   coarse.elevation_bin_deg = 0.4;
                                   return coarse;
                                 }()}) {
    const BinGrid grid(c);
    // Lengths around the 256-point chunk, starting one point in.
    std::vector<uint32_t> bins(points.size(), 0);
    grid.binsOf(points.data(), points.size(), bins.data());
    for (std::size_t k = 0; k < points.size(); ++k)
      ASSERT_EQ(bins[k], grid.binOf(points[k])) << k << ": " << points[k].transpose();
    for (std::size_t n : {0u, 1u, 3u, 255u, 256u, 257u, 1029u}) {
      std::vector<uint32_t> part(n + 1, 777u);
      grid.binsOf(points.data() + 1, n, part.data());
      for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(part[k], bins[k + 1]) << n << " " << k;
      EXPECT_EQ(part[n], 777u);  // nothing written past n
    }
    // The same bins from the points given by axis.
    std::vector<float> x, y, z;
    for (const auto& p : points) x.push_back(p.x()), y.push_back(p.y()), z.push_back(p.z());
    std::vector<uint32_t> by_axis(points.size(), 0);
    grid.binsOf(x.data(), y.data(), z.data(), points.size(), by_axis.data());
    EXPECT_EQ(by_axis, bins);
  }
}

TEST(SphericalBins, PointsThatAreNotFiniteGetABinInRange) {
  const BinGrid grid(CullingConfig{});
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> points = {{nan, 0.f, 0.f}, {0.f, nan, 1.f},  {1.f, 1.f, nan},
                                               {inf, 0.f, 0.f}, {-inf, inf, 0.f}, {1.f, 2.f, -inf}};
  std::vector<uint32_t> bins(points.size());
  grid.binsOf(points.data(), points.size(), bins.data());
  for (uint32_t b : bins) EXPECT_LT(b, grid.size());
}

}  // namespace
