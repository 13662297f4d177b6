#include <gtest/gtest.h>

#include <array>
#include <map>
#include <random>

#include "unilips/core/voxel_hash_map.hpp"

using namespace unilips::core;

TEST(VoxelHashMap, BucketsAndCaps) {
  VoxelHashMap map(1.0, 3);
  EXPECT_EQ(map.voxelOf({-0.1f, 0.5f, 2.5f}), Voxel(-1, 0, 2));
  for (int i = 0; i < 10; ++i) map.add(Eigen::Vector3f(0.1f * i / 10, 0.5f, 0.5f));
  map.add(Eigen::Vector3f(5.5f, 0.5f, 0.5f));
  EXPECT_EQ(map.numVoxels(), 2u);
  EXPECT_EQ(map.points().size(), 4u);  // 3 kept in the first voxel + 1
  EXPECT_EQ(map.pointsIn(Voxel(0, 0, 0)).size(), 3u);
  EXPECT_TRUE(map.pointsIn(Voxel(1, 0, 0)).empty());
}

TEST(VoxelHashMap, NearestAndRemoval) {
  VoxelHashMap map(0.5);
  map.add(std::vector<Eigen::Vector3f>{{0, 0, 0}, {0.6f, 0, 0}, {10, 10, 10}});
  Eigen::Vector3f p;
  double d = 0;
  ASSERT_TRUE(map.nearest({0.5f, 0.1f, 0}, p, d));
  EXPECT_TRUE(p.isApprox(Eigen::Vector3f(0.6f, 0, 0)));
  EXPECT_NEAR(d, std::sqrt(0.01 + 0.01), 1e-6);
  EXPECT_FALSE(map.nearest({5, 5, 5}, p, d));  // nothing in the 27 voxels around
  map.removeFarFrom({0, 0, 0}, 2.0);
  EXPECT_EQ(map.numVoxels(), 2u);
}

// The pruned 27-voxel search returns what a brute-force search over those voxels returns.
TEST(VoxelHashMap, NearestMatchesBruteForceOverNeighbourVoxels) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-4.f, 4.f);
  VoxelHashMap map(1.0, 5);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  map.add(pts);
  const auto stored = map.points();
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng));
    const Voxel c = map.voxelOf(q);
    float best = 1e9f;
    for (const auto& p : stored) {
      if ((map.voxelOf(p) - c).cwiseAbs().maxCoeff() > 1) continue;
      best = std::min(best, (p - q).norm());
    }
    Eigen::Vector3f found;
    double d = 0;
    ASSERT_TRUE(map.nearest(q, found, d));
    EXPECT_NEAR(d, best, 1e-5);
  }
}

// A query walk with small steps (an ICP's iterations), one memo along it: each answer is the
// plain search's, to the bit, whether the step stayed in the voxel (the memo's look-ups reused)
// or left it (the memo started afresh). Sparse points, so that many voxels are empty.
TEST(VoxelHashMap, NearestWithAMemoIsThePlainSearch) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-4.f, 4.f);
  std::normal_distribution<float> step(0.f, 0.12f);
  VoxelHashMap map(1.0, 4);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  pts.push_back(pts[7]);  // a tie: the first one kept wins both ways
  map.add(pts);
  int stayed = 0, moved = 0, found = 0;
  for (int walk = 0; walk < 200; ++walk) {
    VoxelHashMap::NeighbourMemo memo;
    Eigen::Vector3f q(u(rng), u(rng), u(rng));
    for (int k = 0; k < 40; ++k) {
      const Voxel before = memo.centre;
      const bool had = memo.valid;
      Eigen::Vector3f a = Eigen::Vector3f::Zero(), b = Eigen::Vector3f::Constant(-1.f);
      double da = -1, db = -2;
      const bool fa = map.nearest(q, a, da);
      const bool fb = map.nearest(q, memo, b, db);
      ASSERT_EQ(fa, fb) << "walk " << walk << " step " << k;
      if (fa) {
        ++found;
        EXPECT_EQ(a, b) << "walk " << walk << " step " << k;
        EXPECT_EQ(da, db);
      }
      if (had) (memo.centre == before ? stayed : moved)++;
      q += Eigen::Vector3f(step(rng), step(rng), step(rng));
    }
  }
  EXPECT_GT(stayed, 3000);  // both paths were taken many times
  EXPECT_GT(moved, 500);
  EXPECT_GT(found, 4000);
}

// Removal shifts entries back inside the open-addressing table: after many rounds of adds and
// removals around a moving origin (the odometry's use), every voxel left holds exactly the
// points a plain std::map of voxels holds, in the same order, and removed ones hold none.
TEST(VoxelHashMap, AddsAndRemovalsMatchAReferenceMap) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-30.f, 30.f);
  VoxelHashMap map(1.0, 4);
  std::map<std::array<int, 3>, std::vector<Eigen::Vector3f>> ref;
  const auto key = [&](const Eigen::Vector3f& p) {
    const Voxel v = map.voxelOf(p);
    return std::array<int, 3>{v.x(), v.y(), v.z()};
  };
  for (int round = 0; round < 40; ++round) {
    const Eigen::Vector3f origin(2.f * round, 0.5f * round, 0.f);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3f p = origin + Eigen::Vector3f(u(rng), u(rng), 0.1f * u(rng));
      map.add(p);
      auto& bucket = ref[key(p)];
      if (bucket.size() < 4) bucket.push_back(p);
    }
    map.removeFarFrom(origin, 25.0);
    for (auto it = ref.begin(); it != ref.end();)
      it = (it->second.front() - origin).squaredNorm() > 625.0 ? ref.erase(it) : std::next(it);
    ASSERT_EQ(map.numVoxels(), ref.size()) << round;
  }
  std::size_t stored = 0;
  for (const auto& [k, pts] : ref) {
    const auto got = map.pointsIn(Voxel(k[0], k[1], k[2]));
    ASSERT_EQ(std::vector<Eigen::Vector3f>(got.begin(), got.end()), pts);
    stored += pts.size();
  }
  EXPECT_EQ(map.points().size(), stored);
  EXPECT_TRUE(map.pointsIn(Voxel(0, 0, 0)).empty());  // far behind the last origin
  map.clear();
  EXPECT_EQ(map.numVoxels(), 0u);
  EXPECT_TRUE(map.points().empty());
}

// The first point of each voxel, in input order, as a std::map of the voxels seen gives; with
// negative and far coordinates and more voxels than the table first holds.
TEST(VoxelDownsample, FirstPointPerVoxelInInputOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 60000; ++i) pts.emplace_back(u(rng), u(rng), 0.05f * u(rng));
  for (int i = 0; i < 100; ++i) pts.emplace_back(1e6f + i, -2e6f, 3e4f);  // beyond 2^20 voxels
  const VoxelHashMap grid(0.5);
  std::map<std::array<int, 3>, bool> seen;
  std::vector<Eigen::Vector3f> expected;
  for (const auto& p : pts) {
    const Voxel v = grid.voxelOf(p);
    if (seen.emplace(std::array<int, 3>{v.x(), v.y(), v.z()}, true).second) expected.push_back(p);
  }
  EXPECT_EQ(voxelDownsample(pts, 0.5), expected);
  EXPECT_TRUE(voxelDownsample({}, 0.5).empty());
  // firstInVoxel names the same points by index, increasing.
  const std::vector<std::size_t> first = firstInVoxel(pts, 0.5);
  ASSERT_EQ(first.size(), expected.size());
  for (std::size_t j = 0; j < first.size(); ++j) {
    if (j > 0) {
      EXPECT_LT(first[j - 1], first[j]);
    }
    EXPECT_EQ(pts[first[j]], expected[j]);
  }
  EXPECT_TRUE(firstInVoxel({}, 0.5).empty());
}

// Big arrays on the huge-page allocator hold their values, small ones too, and grow like any
// vector (the 2 MB alignment is an implementation detail).
TEST(HugePageAllocator, SmallAndBigVectors) {
  unilips::core::HugeVector<int> small(10, 7), big;
  for (int i = 0; i < 3000000; ++i) big.push_back(i);
  EXPECT_EQ(small[9], 7);
  EXPECT_EQ(big.size(), 3000000u);
  long sum = 0;
  for (const int v : big) sum += v;
  EXPECT_EQ(sum, 2999999L * 3000000L / 2);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % (std::uintptr_t{1} << 21), 0u);
}
