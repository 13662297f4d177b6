#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "unilips/core/kdtree.hpp"

using namespace unilips::core;

namespace {
std::vector<Eigen::Vector3f> randomCloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  std::vector<Eigen::Vector3f> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  return pts;
}
}  // namespace

// Compares radius and k-NN queries with brute force (the independent reference).
TEST(KdTree, MatchesBruteForce) {
  const auto pts = randomCloud(5000, 3);
  const KdTree tree(pts);
  const auto queries = randomCloud(50, 4);
  for (const auto& q : queries) {
    std::vector<std::pair<float, std::size_t>> all;
    for (std::size_t i = 0; i < pts.size(); ++i) all.push_back({(pts[i] - q).squaredNorm(), i});
    std::sort(all.begin(), all.end());
    const auto knn = tree.knn(q, 7);
    ASSERT_EQ(knn.size(), 7u);
    for (int k = 0; k < 7; ++k) {
      EXPECT_EQ(knn[k].index, all[k].second);
      EXPECT_NEAR(knn[k].distance_sq, all[k].first, 1e-5);
    }
    const float r = 0.8f;
    const auto within = tree.radius(q, r);
    const auto expected =
        std::count_if(all.begin(), all.end(), [&](auto& a) { return a.first <= r * r; });
    EXPECT_EQ(static_cast<long>(within.size()), expected);
    for (std::size_t k = 1; k < within.size(); ++k)
      EXPECT_LE(within[k - 1].distance_sq, within[k].distance_sq);
    EXPECT_EQ(tree.nearest(q).index, all[0].second);
  }
}

TEST(KdTree, EmptyAndSmallTrees) {
  const KdTree empty(std::vector<Eigen::Vector3f>{});
  EXPECT_EQ(empty.nearest({0, 0, 0}).index, empty.size());
  EXPECT_TRUE(empty.knn({0, 0, 0}, 3).empty());
  const KdTree two({{0, 0, 0}, {1, 0, 0}});
  EXPECT_EQ(two.knn({0.9f, 0, 0}, 5).size(), 2u);
  EXPECT_EQ(two.nearest({0.9f, 0, 0}).index, 1u);
}
