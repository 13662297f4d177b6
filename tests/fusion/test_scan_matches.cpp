#include <gtest/gtest.h>

#include <limits>

#include "../support/random_cloud.hpp"
#include "unilips/fusion/map_index.hpp"

using unilips::fusion::MapIndex;
using unilips::test::randomCloud;

// matchScan() is nearest() of every scan point moved by the pose; within() narrows the radius.
TEST(ScanMatches, MatchScanIsNearestPerPoint) {
  const auto pts = randomCloud(20000, 5.f, 9);
  auto scan = randomCloud(3000, 5.f, 10);
  scan[3].y() = std::numeric_limits<float>::quiet_NaN();
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.rotate(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitZ()));
  T.translation() = Eigen::Vector3f(0.2f, -0.1f, 0.05f);
  const MapIndex index(pts, 0.3f);
  const unilips::fusion::ScanMatches m = unilips::fusion::matchScan(index, scan, T, 1.f);
  ASSERT_EQ(m.match.size(), scan.size());
  EXPECT_EQ(m.radius_m, 1.f);
  for (std::size_t j = 0; j < scan.size(); ++j) {
    float d2 = 0.f;
    ASSERT_EQ(m.match[j].index, index.nearest(T * scan[j], 1.f, &d2)) << j;
    EXPECT_EQ(m.match[j].distance_sq, m.match[j].index >= 0 ? d2 : 0.f);
    for (const float r : {0.f, 0.1f, 0.2f, 1.f})
      ASSERT_EQ(m.within(j, r), index.nearest(T * scan[j], r));
  }
  EXPECT_EQ(m.match[3].index, -1);
}
