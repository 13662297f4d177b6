#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "unilips/outputs/densify/seen_through.hpp"

namespace unilips::densify {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Vector3f direction(double azimuth_deg, double elevation_deg, double range_m) {
  const double a = azimuth_deg * kDeg, e = elevation_deg * kDeg;
  return (range_m *
          Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)))
      .cast<float>();
}

// Beams of an hdl64-like scan: 0.2 deg azimuth steps, rings 0.4 deg apart, between -24 and +2 deg.
template <typename RangeOf>
std::vector<Eigen::Vector3f> scan(RangeOf range_of) {
  std::vector<Eigen::Vector3f> s;
  for (double e = -24.0; e <= 2.0; e += 0.4)
    for (double a = -180.0; a < 180.0; a += 0.2) {
      const double r = range_of(a, e);
      if (r > 0) s.push_back(direction(a + 0.1, e + 0.05, r));
    }
  return s;
}

// A wall 20 m ahead fills -30..30 deg of azimuth; beyond it nothing returns.
TEST(SeenThrough, PointsInFrontOfTheReturnsAreSeenThroughOthersNot) {
  const auto raw = scan([](double a, double e) { return std::abs(a) < 30 && e > -5 ? 20.0 : 0; });
  const RawScanBins bins(raw, SeenThroughConfig{});
  EXPECT_TRUE(bins.seenThrough(direction(10.1, 0.05, 10.0)));   // a floater at 10 m
  EXPECT_TRUE(bins.seenThrough(direction(-20.1, 1.05, 18.0)));  // 18 + 1 + 0.9 < 20
  EXPECT_FALSE(bins.seenThrough(direction(10.1, 0.05, 19.5)));  // on the wall, within T(r)
  EXPECT_FALSE(bins.seenThrough(direction(10.1, 0.05, 35.0)));  // behind the wall: occluded
  EXPECT_FALSE(bins.seenThrough(direction(90.1, 0.05, 10.0)));  // no return in the bin
  EXPECT_FALSE(bins.seenThrough(direction(10.1, 20.0, 5.0)));   // above the scan's rings
  EXPECT_FALSE(bins.seenThrough(Eigen::Vector3f::Zero()));
}

// Ground at -1.73 m: a point on it lies in a bin whose return is on the ground a little farther
// or nearer (within T(r) at grazing incidence); a point 1 m above the ground, where the beams
// pass on their way down, is seen through.
TEST(SeenThrough, GroundStaysAndAPointAboveItDoesNot) {
  const double h = 1.73;
  const auto ground_range = [h](double, double e) {
    return e < -0.5 ? h / std::sin(-e * kDeg) : 0.0;
  };
  const RawScanBins bins(scan(ground_range), SeenThroughConfig{});
  int seen = 0, tried = 0;
  for (double x = 4.0; x <= 60.0; x += 0.37)
    for (double y = -10.0; y <= 10.0; y += 1.3) {
      ++tried;
      seen += bins.seenThrough(
          Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(-h)));
    }
  EXPECT_GT(tried, 2000);
  EXPECT_EQ(seen, 0);
  int above = 0, above_tried = 0;
  for (double x = 5.0; x <= 15.0; x += 0.5, ++above_tried)
    above += bins.seenThrough(
        Eigen::Vector3f(static_cast<float>(x), 0.3f, static_cast<float>(-h + 1.0)));
  EXPECT_EQ(above, above_tried);
}

// The nearest returns written per culling bin (the dense frame's gather keeps them beside its
// r_min) give the same verdict as the bin's own test, for culling bins that split the
// free-space bins evenly and for ones that do not; bins outside the rows written never see
// through.
TEST(SeenThrough, NearestPerCullingBinGivesTheBinsVerdict) {
  const auto raw = scan([](double a, double e) {
    return std::abs(a) < 30 && e > -5 ? 20.0 : (e < -10 ? 8.0 + 0.01 * (a + 180) : 0.0);
  });
  CullingConfig even, uneven;
  uneven.azimuth_bin_deg = 0.3, uneven.elevation_bin_deg = 0.25;
  const std::vector<float> ranges = {0.3f, 2.0f, 6.5f, 9.0f, 10.0f, 18.0f, 19.5f, 35.0f};
  for (const CullingConfig& culling : {even, uneven}) {
    RawScanBins bins(raw, SeenThroughConfig{}, culling);
    const detail::BinGrid grid(culling);
    const float kUnset = -7.f;
    std::vector<float> table(2 * grid.size(), kUnset);
    const auto [first, end] = bins.writeNearest(table.data() + 1, 2);
    ASSERT_LT(first, end);
    EXPECT_GT(first, 0u);         // rows below the scan's lowest ring hold no return
    EXPECT_LT(end, grid.size());  // nor rows above its highest
    EXPECT_EQ(first % static_cast<std::size_t>(grid.cols), 0u);  // whole rows
    int seen = 0;
    for (std::size_t b = 0; b < grid.size(); ++b) {
      EXPECT_EQ(table[2 * b], kUnset) << b;  // the other values are left alone
      const bool inside = b >= first && b < end;
      if (!inside) EXPECT_EQ(table[2 * b + 1], kUnset) << b;
      for (const float r : ranges) {
        const bool expected = bins.seenThroughInBin(static_cast<uint32_t>(b), r);
        seen += expected;
        if (inside)
          ASSERT_EQ(bins.seenThroughAt(table[2 * b + 1], r), expected) << b << " " << r;
        else
          ASSERT_FALSE(expected) << b << " " << r;
      }
    }
    EXPECT_GT(seen, 10000);
    bins.reset({});
    EXPECT_EQ(bins.writeNearest(table.data() + 1, 2), (std::pair<std::size_t, std::size_t>{0, 0}));
  }
}

TEST(SeenThrough, RejectsInvalidBinsAndThresholds) {
  SeenThroughConfig c;
  c.azimuth_bin_deg = 0;
  EXPECT_THROW(RawScanBins({}, c), std::invalid_argument);
  c = SeenThroughConfig{};
  c.elevation_bin_deg = 400;
  EXPECT_THROW(RawScanBins({}, c), std::invalid_argument);
  c = SeenThroughConfig{};
  c.alpha = -0.1;
  EXPECT_THROW(RawScanBins({}, c), std::invalid_argument);
  EXPECT_FALSE(RawScanBins({}, SeenThroughConfig{}).seenThrough(Eigen::Vector3f(5, 0, 0)));
}

}  // namespace
}  // namespace unilips::densify
