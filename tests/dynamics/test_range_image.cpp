// Building blocks of f_mos on hand-made scenes: the fast atan2, range images, voxel clusters,
// the ground mask, and segmentMoving on a box world cast analytically.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "unilips/dynamics/cluster.hpp"
#include "unilips/dynamics/mos.hpp"
#include "unilips/dynamics/range_image.hpp"

using namespace unilips;

namespace {

// Slab test: distance along the unit ray o + s d to the box, or a negative value on a miss.
float hitBox(const Eigen::AlignedBox3f& b, const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  float lo = 0, hi = 1e9f;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-9f) {
      if (o[a] < b.min()[a] || o[a] > b.max()[a]) return -1;
      continue;
    }
    float t0 = (b.min()[a] - o[a]) / d[a], t1 = (b.max()[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return lo <= hi && lo > 0 ? lo : -1;
}

// A 64-beam spin (-24..+2 deg, 0.2 deg columns, 100 m) from `sensor` (world position, axes
// aligned with the world) against boxes; points in the sensor frame, tag per point.
core::PointCloud castScan(const Eigen::Vector3f& sensor,
                          const std::vector<Eigen::AlignedBox3f>& boxes, std::vector<int>* tags) {
  core::PointCloud scan;
  for (int b = 0; b < 64; ++b) {
    const float el = (-24.f + 26.f * b / 63.f) * float(M_PI) / 180.f;
    for (int c = 0; c < 1800; ++c) {
      const float az = (c * 0.2f - 180.f) * float(M_PI) / 180.f;
      const Eigen::Vector3f d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      float best = 100.f;
      int tag = -1;
      for (std::size_t k = 0; k < boxes.size(); ++k) {
        const float s = hitBox(boxes[k], sensor, d);
        if (s > 0 && s < best) best = s, tag = static_cast<int>(k);
      }
      if (tag < 0) continue;
      scan.push_back(d * best, 0.5f, 0.f);
      tags->push_back(tag);
    }
  }
  return scan;
}

Eigen::AlignedBox3f box(float x0, float y0, float z0, float x1, float y1, float z1) {
  return {Eigen::Vector3f(x0, y0, z0), Eigen::Vector3f(x1, y1, z1)};
}

// Ground (z = -1.73 relative to the sensor's start), a wall, and two car bodies with 0.28 m
// ground clearance (what is lower counts as ground): a parked one and a mover.
enum Tag { kGround, kWall, kParked, kMover };

struct BoxWorld {
  std::vector<core::PointCloud> scans;
  std::vector<std::vector<int>> tags;
  std::vector<Eigen::Isometry3d> poses;
};

// 11 scans at 10 Hz; the ego drives along +x at ego_speed; the mover starts at mover_start and
// drives with mover_velocity (m/s).
BoxWorld makeBoxWorld(float ego_speed, const Eigen::Vector3f& mover_start,
                      const Eigen::Vector3f& mover_velocity) {
  BoxWorld w;
  for (int i = 0; i < 11; ++i) {
    const float t = 0.1f * i;
    const Eigen::Vector3f sensor(ego_speed * t, 0, 0);
    const Eigen::Vector3f m = mover_start + mover_velocity * t;
    const std::vector<Eigen::AlignedBox3f> boxes = {
        box(-200, -200, -1.83f, 200, 200, -1.73f), box(-200, 12, -1.73f, 200, 13, 6),
        box(8, -6, -1.45f, 12.5f, -4.2f, -0.23f),
        box(m.x() - 2.3f, m.y() - 0.9f, -1.45f, m.x() + 2.3f, m.y() + 0.9f, -0.23f)};
    std::vector<int> tags;
    w.scans.push_back(castScan(sensor, boxes, &tags));
    w.tags.push_back(std::move(tags));
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = sensor.cast<double>();
    w.poses.push_back(T);
  }
  return w;
}

// Share of the points with `tag` in scan 5 that segmentMoving flags.
double flaggedShare(const BoxWorld& w, int tag, const std::vector<uint8_t>& flags) {
  long n = 0, f = 0;
  for (std::size_t i = 0; i < flags.size(); ++i)
    if (w.tags[5][i] == tag) ++n, f += flags[i];
  return n ? double(f) / n : -1;
}

std::vector<uint8_t> segmentMiddle(const BoxWorld& w) {
  std::vector<const core::PointCloud*> ptrs;
  for (const auto& s : w.scans) ptrs.push_back(&s);
  return dynamics::segmentMoving(ptrs, w.poses, 5);
}

}  // namespace

TEST(RangeImage, FastAtan2IsAccurate) {
  float worst = 0;
  for (int i = 0; i < 3600; ++i) {
    const double a = i * M_PI / 1800 - M_PI;
    for (double r : {0.01, 1.0, 250.0}) {
      const float y = float(r * std::sin(a)), x = float(r * std::cos(a));
      worst = std::max(worst, std::abs(dynamics::fastAtan2(y, x) - std::atan2(y, x)));
    }
  }
  EXPECT_LT(worst, 2e-5f);
  EXPECT_EQ(dynamics::fastAtan2(0, 0), 0.f);
}

TEST(RangeImage, NearestRangeAroundADirection) {
  std::vector<int> tags;
  // A wall 10 m ahead, and a post at 5 m in front of it.
  const auto scan =
      castScan(Eigen::Vector3f::Zero(),
               {box(10, -20, -5, 11, 20, 5), box(5, -0.1f, -5, 5.2f, 0.1f, 5)}, &tags);
  const auto img = dynamics::buildRangeImage(scan);
  ASSERT_FALSE(img.empty());
  EXPECT_NEAR(img.at(Eigen::Vector3f(10, 5, 0)), 10 / std::cos(std::atan(0.5f)), 0.15f);
  // Beside the post, its neighbourhood still holds the post.
  EXPECT_NEAR(img.at(Eigen::Vector3f(10, 0.25f, 0)), 5.0f, 0.05f);
  EXPECT_EQ(img.at(Eigen::Vector3f(-10, 0, 0)), 0.f);  // nothing behind the sensor
  EXPECT_EQ(img.at(Eigen::Vector3f(1, 0, 5)), 0.f);    // above the field of view
  EXPECT_TRUE(dynamics::buildRangeImage(core::PointCloud{}).empty());
}

// atMany gives at() of every point, bit for bit: inside the image, above and below its field of
// view, behind the sensor, on the +-180 deg seam and at the sensor itself, for batches longer
// and shorter than its staging chunk.
TEST(RangeImage, AtManyEqualsAt) {
  std::vector<int> tags;
  const auto scan = castScan(
      Eigen::Vector3f::Zero(),
      {box(10, -20, -5, 11, 20, 5), box(5, -0.1f, -5, 5.2f, 0.1f, 5), box(-30, -8, -4, -29, 8, 6)},
      &tags);
  const auto img = dynamics::buildRangeImage(scan);
  ASSERT_FALSE(img.empty());
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-40.f, 40.f), h(-15.f, 15.f);
  std::vector<float> x, y, z;
  for (int i = 0; i < 1000; ++i) {
    x.push_back(u(rng)), y.push_back(u(rng)), z.push_back(h(rng));
  }
  for (const float s : {-1.f, 1.f}) {  // the seam, both sides
    x.push_back(-20.f), y.push_back(s * 1e-6f), z.push_back(0.5f);
    x.push_back(-20.f), y.push_back(s * 0.f), z.push_back(0.f);
  }
  x.push_back(0.f), y.push_back(0.f), z.push_back(0.f);  // the sensor itself
  std::size_t known = 0;
  for (const std::size_t n : {x.size(), std::size_t{7}}) {
    std::vector<float> out(n, -1.f);
    img.atMany(x.data(), y.data(), z.data(), n, out.data());
    for (std::size_t i = 0; i < n; ++i) {
      const float want = img.at(Eigen::Vector3f(x[i], y[i], z[i]));
      EXPECT_EQ(std::memcmp(&out[i], &want, sizeof want), 0) << i << ": " << out[i] << " " << want;
      known += want > 0.f;
    }
  }
  EXPECT_GT(known, 100u);  // some points fall on returns, the rest outside them
  std::vector<float> none(3, -1.f);
  dynamics::RangeImage{}.atMany(x.data(), y.data(), z.data(), 3, none.data());
  EXPECT_EQ(none, std::vector<float>(3, 0.f));
}

// buildRangeImage (vectorised) equals the image built point by point from at()'s arithmetic
// (fastAtan2, Eigen's squaredNorm) and a 3 x 3 min filter that wraps in azimuth, bit for bit:
// a random scan with points nearer than the minimum range, on the +-180 deg seam, at the top
// and bottom of the field of view, and not finite.
TEST(RangeImage, BuildEqualsAPointByPointReference) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> az(-3.1416f, 3.1416f), el(-0.43f, 0.05f), r(0.2f, 90.f);
  core::PointCloud scan;
  for (int i = 0; i < 30000; ++i) {
    const float a = az(rng), e = el(rng), d = r(rng);
    scan.xyz.emplace_back(d * std::cos(e) * std::cos(a), d * std::cos(e) * std::sin(a),
                          d * std::sin(e));
  }
  scan.xyz.emplace_back(-20.f, 0.f, 0.5f);
  scan.xyz.emplace_back(-20.f, -0.f, 0.5f);
  scan.xyz.emplace_back(-20.f, 1e-6f, -0.5f);
  scan.xyz.emplace_back(std::nanf(""), 1.f, 1.f);
  const dynamics::RangeImageConfig config;
  const auto img = dynamics::buildRangeImage(scan, config);
  ASSERT_FALSE(img.empty());

  // The reference, from the same field of view.
  const float min_sq = config.min_range_m * config.min_range_m;
  float lo = 1e9f, hi = -1e9f;
  for (const auto& p : scan.xyz) {
    if (!(p.squaredNorm() >= min_sq)) continue;
    const float e = dynamics::fastAtan2(p.z(), std::sqrt(p.x() * p.x() + p.y() * p.y()));
    lo = std::min(lo, e), hi = std::max(hi, e);
  }
  ASSERT_EQ(img.el_min_rad, lo - 0.5f * img.res_rad);
  ASSERT_EQ(img.rows, static_cast<int>((hi - img.el_min_rad) / img.res_rad) + 1);
  const float none = std::numeric_limits<float>::max();
  std::vector<float> raw(static_cast<std::size_t>(img.rows) * img.cols, none);
  for (const auto& p : scan.xyz) {
    if (!(p.squaredNorm() >= min_sq)) continue;
    const float e = dynamics::fastAtan2(p.z(), std::sqrt(p.x() * p.x() + p.y() * p.y()));
    const int row = std::min(img.rows - 1, static_cast<int>((e - img.el_min_rad) / img.res_rad));
    int col =
        static_cast<int>((dynamics::fastAtan2(p.y(), p.x()) + 3.14159265358979f) / img.res_rad);
    col = col >= img.cols ? col - img.cols : (col < 0 ? col + img.cols : col);
    float& px = raw[static_cast<std::size_t>(row) * img.cols + col];
    px = std::min(px, std::sqrt(p.squaredNorm()));
  }
  std::size_t filled = 0;
  for (int row = 0; row < img.rows; ++row)
    for (int col = 0; col < img.cols; ++col) {
      float m = none;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = row + dr, cc = (col + dc + img.cols) % img.cols;
          if (rr >= 0 && rr < img.rows)
            m = std::min(m, raw[static_cast<std::size_t>(rr) * img.cols + cc]);
        }
      const float want = m == none ? 0.f : m;
      const float got = img.min_range[static_cast<std::size_t>(row) * img.cols + col];
      ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << row << " " << col;
      filled += want > 0.f;
    }
  EXPECT_GT(filled, img.min_range.size() / 2);  // most pixels hold a return
}

TEST(Cluster, VoxelChainsLinkPoints) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(0.1f * i, 0, 0);  // a 2 m rod
  for (int i = 0; i < 5; ++i) pts.emplace_back(5 + 0.1f * i, 0, 0);
  pts.emplace_back(-3, 0, 0);
  std::vector<uint8_t> use(pts.size(), 1);
  use.back() = 0;
  int n = 0;
  const auto c = dynamics::voxelClusters(pts, 0.3f, use, &n);
  EXPECT_EQ(n, 2);
  EXPECT_EQ(c[0], c[19]);
  EXPECT_NE(c[0], c[20]);
  EXPECT_EQ(c.back(), dynamics::kNoCluster);
}

// The flat voxel table keeps the first value of a key, grows past half load, and packs
// negative coordinates apart from positive ones.
TEST(Cluster, VoxelTableStoresAndGrows) {
  dynamics::VoxelTable t(4);
  for (int i = 0; i < 1000; ++i) {
    const auto [v, fresh] = t.emplace(dynamics::packVoxel(i % 37 - 18, i / 37, -i), i);
    EXPECT_TRUE(fresh);
    EXPECT_EQ(v, i);
  }
  EXPECT_EQ(t.size(), 1000u);
  EXPECT_EQ(t.emplace(dynamics::packVoxel(-18, 0, 0), 5).first, 0);  // kept: 0, not 5
  EXPECT_EQ(t.find(dynamics::packVoxel(1 % 37 - 18, 0, -1)), 1);
  EXPECT_EQ(t.find(dynamics::packVoxel(18, 0, 1)), -1);
  EXPECT_NE(dynamics::packVoxel(-1, 0, 0), dynamics::packVoxel(1, 0, 0));
}

TEST(Ground, PlaneIsGroundObjectsAreNot) {
  std::vector<int> tags;
  const auto scan =
      castScan(Eigen::Vector3f::Zero(),
               {box(-100, -100, -1.83f, 100, 100, -1.73f), box(6, -1, -1.73f, 10, 1, 0)}, &tags);
  const auto ground = dynamics::groundMask(scan, Eigen::Matrix3d::Identity());
  long plane = 0, plane_ground = 0, high = 0, high_ground = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (tags[i] == 0 && scan.xyz[i].norm() < 75) ++plane, plane_ground += ground[i];
    if (tags[i] == 1 && scan.xyz[i].z() > -1.4f) ++high, high_ground += ground[i];
  }
  EXPECT_GT(plane_ground, 0.99 * plane);
  EXPECT_EQ(high_ground, 0);
  EXPECT_GT(high, 100);
}

// A car crossing in front of the ego is moving; the parked car, the wall and the ground are not.
TEST(Mos, CrossingCarIsMovingParkedCarIsNot) {
  const BoxWorld w = makeBoxWorld(8, {20, -8, 0}, {0, 6, 0});
  const auto flags = segmentMiddle(w);
  EXPECT_GT(flaggedShare(w, kMover, flags), 0.9);
  EXPECT_EQ(flaggedShare(w, kParked, flags), 0.0);
  EXPECT_EQ(flaggedShare(w, kWall, flags), 0.0);
  EXPECT_EQ(flaggedShare(w, kGround, flags), 0.0);
}

// An oncoming car in the next lane is moving.
TEST(Mos, OncomingCarIsMoving) {
  const BoxWorld w = makeBoxWorld(8, {40, 3.5f, 0}, {-8, 0, 0});
  EXPECT_GT(flaggedShare(w, kMover, segmentMiddle(w)), 0.9);
}

// A car ahead in the ego's lane at the ego's speed looks static in the sensor frame, but in the
// world it vacates the road behind it, which the following ego sees through in later scans.
TEST(Mos, CarFollowedAtTheSameSpeedIsMoving) {
  const BoxWorld w = makeBoxWorld(8, {15, 0, 0}, {8, 0, 0});
  EXPECT_GT(flaggedShare(w, kMover, segmentMiddle(w)), 0.9);
}

// The blind spot: an object that moves less than the free-space margin over the window (here
// 0.3 m/s, 0.15 m in half a second) frees no space that a scan could see; it stays static.
TEST(Mos, VerySlowMoverIsNotSeen) {
  const BoxWorld w = makeBoxWorld(8, {20, -8, 0}, {0, 0.3f, 0});
  EXPECT_LT(flaggedShare(w, kMover, segmentMiddle(w)), 0.05);
}
