#include <gtest/gtest.h>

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
  ASSERT_NE(map.pointsIn(Voxel(0, 0, 0)), nullptr);
  EXPECT_EQ(map.pointsIn(Voxel(0, 0, 0))->size(), 3u);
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
