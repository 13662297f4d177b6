// detail::toSensor (vectorised, its own compile flags) against the Eigen expressions of
// StaticMapTiles::gather(), to the bit: the sensor-frame point, its float norm and the range
// test, for whole and cut chunks, at a pose far from the origin and with a rotation about every
// axis (so that every term of the 3 x 3 product counts).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "unilips/outputs/densify/sensor_lanes.hpp"

namespace {

using unilips::densify::detail::kSensorChunk;
using unilips::densify::detail::SensorFrame;
using unilips::densify::detail::toSensor;

struct Reference {
  std::vector<Eigen::Vector3f> q;
  std::vector<float> range;
  std::vector<uint32_t> offset;
};

// What gather() and the culling compute, point by point.
Reference eigenReference(const Eigen::Isometry3d& T, const std::vector<Eigen::Vector3f>& p,
                         double r2, bool whole) {
  const Eigen::Vector3d t = T.translation();
  const Eigen::Matrix3d R_lidar_world = T.rotation().transpose();
  Reference ref;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Eigen::Vector3d d = p[k].cast<double>() - t;
    if (!whole && !(d.squaredNorm() <= r2)) continue;
    const Eigen::Vector3f q = (R_lidar_world * d).cast<float>();
    ref.q.push_back(q);
    ref.range.push_back(q.norm());
    ref.offset.push_back(static_cast<uint32_t>(k));
  }
  return ref;
}

TEST(SensorLanes, EqualsTheEigenExpressionsToTheBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(2.3, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).matrix();
  T.translation() << 4321.123456789, -987.654321, 23.456;
  std::vector<Eigen::Vector3f> p;
  for (int k = 0; k < 20000; ++k)
    p.emplace_back(static_cast<float>(T.translation().x() + 300.0 * unit(rng)),
                   static_cast<float>(T.translation().y() + 300.0 * unit(rng)),
                   static_cast<float>(T.translation().z() + 20.0 * unit(rng)));
  // A point at the sensor and one about 250 m away, whose |d|^2 is the limit exactly.
  p.push_back(T.translation().cast<float>());
  p.push_back((T.translation() + Eigen::Vector3d(250.0, 0.0, 0.0)).cast<float>());
  const double r2 = (p.back().cast<double>() - T.translation()).squaredNorm();
  const SensorFrame frame(T);
  for (const bool whole : {false, true}) {
    const Reference ref = eigenReference(T, p, r2, whole);
    // Lengths around the staging chunk, and the whole set.
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, kSensorChunk - 1, kSensorChunk,
                                kSensorChunk + 1, 3 * kSensorChunk + 7, p.size()}) {
      std::vector<float> x, y, z;  // the points by axis, as the map tiles keep them
      for (std::size_t k = 0; k < n; ++k)
        x.push_back(p[k].x()), y.push_back(p[k].y()), z.push_back(p[k].z());
      std::vector<float> qx(n + 1, -7.f), qy(n + 1), qz(n + 1), range(n + 1);
      std::vector<uint32_t> offset(n + 1);
      const std::size_t taken =
          toSensor(frame, x.data(), y.data(), z.data(), n, r2, whole, qx.data(), qy.data(),
                   qz.data(), range.data(), offset.data());
      std::size_t want = 0;
      while (want < ref.offset.size() && ref.offset[want] < n) ++want;
      ASSERT_EQ(taken, want) << "n " << n << " whole " << whole;
      for (std::size_t i = 0; i < taken; ++i) {
        ASSERT_EQ(offset[i], ref.offset[i]) << i;
        ASSERT_EQ(qx[i], ref.q[i].x()) << i;
        ASSERT_EQ(qy[i], ref.q[i].y()) << i;
        ASSERT_EQ(qz[i], ref.q[i].z()) << i;
        ASSERT_EQ(range[i], ref.range[i]) << i;
      }
      if (whole) {
        EXPECT_EQ(qx[n], -7.f);  // nothing written past n
      }
    }
    if (!whole) {
      EXPECT_GT(ref.offset.size(), 5000u);  // both sides of the range test are well filled
      EXPECT_LT(ref.offset.size(), 15000u);
      EXPECT_EQ(ref.offset.back(), p.size() - 1);  // the point at the limit is taken
    }
  }
}

}  // namespace
