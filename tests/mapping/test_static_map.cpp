// Static map: one point per voxel, observers recorded, moving points excluded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "unilips/core/kdtree.hpp"
#include "unilips/mapping/static_map.hpp"

using namespace unilips;

TEST(StaticMap, HandBuiltThreeScans) {
  // World points: A (seen by scans 0 and 2), B (scan 1 only), C (scan 2, but flagged moving in
  // scan 1 where it also appears), D (flagged moving everywhere: absent).
  const Eigen::Vector3d A(10.05, 0.05, 0.05), B(20.05, 5.05, 1.05), C(-5.05, 3.05, 0.55),
      D(7.05, 7.05, 0.05);
  std::vector<Eigen::Isometry3d> poses(3, Eigen::Isometry3d::Identity());
  poses[1].translation() = Eigen::Vector3d(2, 0, 0);
  poses[2] = Eigen::Translation3d(0, 1, 0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  auto local = [&](int s, const Eigen::Vector3d& w) {
    return (poses[s].inverse() * w).cast<float>().eval();
  };
  std::vector<std::vector<Eigen::Vector3f>> scans = {
      {local(0, A), local(0, D), local(0, A + Eigen::Vector3d(0.02, 0, 0))},
      {local(1, B), local(1, C), local(1, D)},
      {local(2, C), local(2, A), local(2, D)}};
  std::vector<std::vector<uint8_t>> moving = {{0, 1, 0}, {0, 1, 1}, {0, 0, 1}};
  const auto map = mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses, 0.1);
  ASSERT_EQ(map.points.size(), 3u);
  ASSERT_EQ(map.observations.size(), 3u);
  // First-seen order: A (scan 0), B (scan 1), C (scan 2).
  EXPECT_NEAR((map.points[0].cast<double>() - (A + Eigen::Vector3d(0.02 / 3, 0, 0))).norm(), 0,
              1e-4);  // centroid of A, A + 2 cm, A
  EXPECT_NEAR((map.points[1].cast<double>() - B).norm(), 0, 1e-4);
  EXPECT_NEAR((map.points[2].cast<double>() - C).norm(), 0, 1e-4);
  EXPECT_EQ(map.observations[0], 2u);  // scans 0 and 2
  EXPECT_EQ(map.observations[1], 1u);
  EXPECT_EQ(map.observations[2], 1u);
}

TEST(StaticMap, OnePointPerVoxelOfADenseCloud) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(0.f, 2.f);
  std::vector<std::vector<Eigen::Vector3f>> scans(4);
  for (auto& s : scans)
    for (int i = 0; i < 20000; ++i) s.emplace_back(u(rng), u(rng), 0.5f * u(rng));
  std::vector<std::vector<uint8_t>> moving(4);  // empty = all static
  std::vector<Eigen::Isometry3d> poses(4, Eigen::Isometry3d::Identity());
  const double voxel = 0.1;
  const auto map = mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses, voxel);
  // 20 x 20 x 10 voxels, all hit; each point is the centroid of its voxel's points, so it lies
  // in that voxel and well inside it.
  EXPECT_EQ(map.points.size(), 4000u);
  std::set<std::tuple<int, int, int>> voxels;
  for (const auto& p : map.points) {
    const Eigen::Vector3i v = (p / voxel).array().floor().cast<int>();
    EXPECT_TRUE(voxels.insert({v.x(), v.y(), v.z()}).second);
    const Eigen::Vector3f centre = (v.cast<float>().array() + 0.5f) * voxel;
    EXPECT_LT((p - centre).cwiseAbs().maxCoeff(), 0.3 * voxel);
  }
  // Neighbouring representatives are about one voxel apart.
  const core::KdTree tree(map.points);
  double min_nn = 1e9;
  for (const auto& p : map.points) {
    const auto nn = tree.knn(p, 2);
    min_nn = std::min(min_nn, std::sqrt(static_cast<double>(nn.back().distance_sq)));
  }
  EXPECT_GT(min_nn, 0.5 * voxel);
  for (const uint32_t obs : map.observations) {
    ASSERT_GE(obs, 1u);
    ASSERT_LE(obs, scans.size());
  }
  EXPECT_THROW(mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses, 0.0),
               std::invalid_argument);
  moving.pop_back();
  EXPECT_THROW(mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses, voxel),
               std::invalid_argument);
}

// The map equals a plain single pass (std::unordered_map, scans in order): same points bit for
// bit, same order, same counts, over many scans with moving flags and voxels shared by scans.
TEST(StaticMap, EqualsASinglePassReference) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-6.f, 6.f);
  std::vector<std::vector<Eigen::Vector3f>> scans(21);
  std::vector<std::vector<uint8_t>> moving(scans.size());
  std::vector<Eigen::Isometry3d> poses(scans.size());
  for (std::size_t s = 0; s < scans.size(); ++s) {
    for (int i = 0; i < 3000; ++i) scans[s].emplace_back(u(rng), u(rng), 0.2f * u(rng));
    if (s % 3 != 0)
      for (std::size_t i = 0; i < scans[s].size(); ++i) moving[s].push_back(rng() % 7 == 0);
    poses[s] = Eigen::Translation3d(0.3 * s, -0.1 * s, 0.01 * s) *
               Eigen::AngleAxisd(0.05 * s, Eigen::Vector3d::UnitZ());
  }
  struct Ref {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    uint32_t count = 0, observations = 0, last = 0;
  };
  std::map<std::tuple<int, int, int>, std::size_t> index;
  std::vector<Ref> ref;
  for (std::size_t s = 0; s < scans.size(); ++s)
    for (std::size_t i = 0; i < scans[s].size(); ++i) {
      if (!moving[s].empty() && moving[s][i]) continue;
      const Eigen::Vector3d p = poses[s] * scans[s][i].cast<double>();
      const Eigen::Vector3i v = (p * 10.0).array().floor().cast<int>();
      const auto [it, fresh] = index.try_emplace({v.x(), v.y(), v.z()}, ref.size());
      if (fresh) ref.emplace_back();
      Ref& r = ref[it->second];
      r.sum += p;
      ++r.count;
      if (r.observations == 0 || r.last != s) ++r.observations, r.last = static_cast<uint32_t>(s);
    }
  const auto map = mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses, 0.1);
  ASSERT_EQ(map.points.size(), ref.size());
  for (std::size_t k = 0; k < ref.size(); ++k) {
    ASSERT_EQ(map.points[k], (ref[k].sum / ref[k].count).cast<float>().eval()) << k;
    ASSERT_EQ(map.observations[k], ref[k].observations) << k;
  }
}

// Scans along a 600 m drive and back to the start (tiles are finished as the drive leaves them
// and the return reaches the first ones again): the map equals the single pass bit for bit.
TEST(StaticMap, ALongDriveThatComesBackEqualsASinglePass) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-40.f, 40.f), h(-1.f, 3.f);
  const std::size_t n = 60;
  std::vector<std::vector<Eigen::Vector3f>> scans(n);
  std::vector<std::vector<uint8_t>> moving(n);
  std::vector<Eigen::Isometry3d> poses(n);
  for (std::size_t s = 0; s < n; ++s) {
    // Out along x for 30 scans (20 m apart), then back along x 5 m to the side.
    const double x = s < 30 ? 20.0 * s : 20.0 * (59 - s);
    poses[s] = Eigen::Translation3d(x, s < 30 ? 0.0 : 5.0, 0.0) *
               Eigen::AngleAxisd(s < 30 ? 0.0 : 3.1, Eigen::Vector3d::UnitZ());
    for (int i = 0; i < 4000; ++i) {
      // A fixed world lattice near the road (shared voxels between scans) plus scan noise.
      scans[s].emplace_back(u(rng), u(rng), h(rng));
      moving[s].push_back(i % 11 == 0);
    }
  }
  // The reference, as in EqualsASinglePassReference.
  std::map<std::tuple<int, int, int>, std::size_t> index;
  std::vector<std::tuple<Eigen::Vector3d, uint32_t, uint32_t, uint32_t>> ref;  // sum, n, obs, last
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t i = 0; i < scans[s].size(); ++i) {
      if (moving[s][i]) continue;
      const Eigen::Vector3d p = poses[s] * scans[s][i].cast<double>();
      const Eigen::Vector3i v = (p * 2.0).array().floor().cast<int>();
      const auto [it, fresh] = index.try_emplace({v.x(), v.y(), v.z()}, ref.size());
      if (fresh) ref.emplace_back(Eigen::Vector3d::Zero(), 0, 0, 0);
      auto& [sum, count, obs, last] = ref[it->second];
      sum += p;
      ++count;
      if (obs == 0 || last != s) ++obs, last = static_cast<uint32_t>(s);
    }
  const auto map = mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses, 0.5);
  ASSERT_EQ(map.points.size(), ref.size());
  std::size_t revisited = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const auto& [sum, count, obs, last] = ref[k];
    ASSERT_EQ(map.points[k], (sum / count).cast<float>().eval()) << k;
    ASSERT_EQ(map.observations[k], obs) << k;
    revisited += obs > 1 && last >= 30 && map.points[k].x() < 100.f;
  }
  EXPECT_GT(revisited, 100u);  // voxels of the first tiles seen again on the way back
}

// Flags of the wrong size for a scan in a later block of scans (the scans are read and placed
// a block at a time, in parallel): the build throws, as for the first scan.
TEST(StaticMap, WrongFlagsOfALaterScanThrow) {
  std::vector<std::vector<Eigen::Vector3f>> scans(20, std::vector<Eigen::Vector3f>(50));
  for (std::size_t s = 0; s < scans.size(); ++s)
    for (std::size_t i = 0; i < scans[s].size(); ++i)
      scans[s][i] = Eigen::Vector3f(0.3f * i + 0.05f, 0.1f * s + 0.05f, 0.05f);  // voxel centres
  std::vector<std::vector<uint8_t>> moving(scans.size());
  const std::vector<Eigen::Isometry3d> poses(scans.size(), Eigen::Isometry3d::Identity());
  EXPECT_EQ(mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses).points.size(),
            50u * 20u);
  moving[13].assign(49, 0);
  EXPECT_THROW(mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses),
               std::invalid_argument);
}
