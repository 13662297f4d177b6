#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/fusion/accumulation.hpp"
#include "unilips/fusion/iwu.hpp"

using namespace unilips::fusion;
namespace label = unilips::core::label;

TEST(LabelCounts, CountsBestAndTies) {
  LabelCounts c;
  EXPECT_EQ(c.best(), 0);
  c.add(0);
  c.add(0xFFFF);
  EXPECT_EQ(c.total(), 0u);
  c.add(label::kRoad);
  c.add(label::kCar);
  c.add(label::kCar);
  c.add(label::kRoad);
  EXPECT_EQ(c.best(), label::kCar);  // 2 : 2, the smaller id
  c.add(label::kRoad);
  EXPECT_EQ(c.best(), label::kRoad);
  EXPECT_EQ(c.movable, 2u);
  EXPECT_EQ(c.non_movable, 3u);
  c.add(label::kMovingCar);  // moving-* ids are movable
  EXPECT_EQ(c.movable, 3u);
}

// A fifth label takes the smallest-count slot (lowest slot on ties) with that count + 1.
TEST(LabelCounts, OverflowIsSpaceSaving) {
  LabelCounts c;
  for (int k = 0; k < 3; ++k) c.add(50);
  for (int k = 0; k < 2; ++k) c.add(40);
  c.add(70);
  c.add(72);
  c.add(10);  // slots 70 and 72 both hold 1: slot 2 (70) is replaced, 10 gets 2
  EXPECT_EQ(c.label[2], 10);
  EXPECT_EQ(c.count[2], 2);
  EXPECT_EQ(c.label[3], 72);
  EXPECT_EQ(c.movable, 1u);
  EXPECT_EQ(c.non_movable, 7u);
  EXPECT_EQ(c.best(), 50);
  LabelCounts s;
  for (int k = 0; k < 70000; ++k) s.add(40);
  EXPECT_EQ(s.count[0], 0xFFFF);
  EXPECT_EQ(s.non_movable, 70000u);
}

// Labelled scan points vote on their nearest map point within 0.2 m after the pose; unlabelled
// points and points without a map point nearby are ignored.
TEST(LabelAccumulator, AssociatesThroughPose) {
  const std::vector<Eigen::Vector3f> map = {{10.f, 0.f, 0.f}, {10.f, 1.f, 0.f}, {12.f, 0.f, 0.f}};
  const MapIndex index(map, 0.3f);
  LabelAccumulator acc(index, map.size());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(5, 0, 0);
  const std::vector<Eigen::Vector3f> scan = {{5.05f, 0.f, 0.f},  // -> map 0
                                             {5.f, 0.9f, 0.1f},  // -> map 1 (0.141 m)
                                             {5.f, 0.5f, 0.f},   // 0.5 m from everything: ignored
                                             {7.f, 0.f, 0.f},    // unlabelled: ignored
                                             {4.9f, 0.f, 0.f}};  // -> map 0
  acc.addScan(scan, T, {label::kCar, label::kRoad, label::kRoad, 0, label::kBuilding});
  EXPECT_EQ(acc.associated(), 3u);
  EXPECT_EQ(acc.countsOf(0).movable, 1u);
  EXPECT_EQ(acc.countsOf(0).non_movable, 1u);
  EXPECT_EQ(acc.countsOf(1).non_movable, 1u);
  EXPECT_EQ(acc.countsOf(2).total(), 0u);
  EXPECT_EQ(acc.labels(), (std::vector<uint16_t>{label::kCar, label::kRoad, 0}));
  EXPECT_THROW(acc.addScan(scan, T, {1, 2}), std::invalid_argument);
  EXPECT_THROW(LabelAccumulator(index, 2), std::invalid_argument);
}

// Same votes for any thread count (the counting runs in scan order).
TEST(LabelAccumulator, DeterministicAcrossThreads) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.f, 3.f), n(-0.15f, 0.15f);
  std::vector<Eigen::Vector3f> map(5000), scan(30000);
  for (auto& p : map) p = {u(rng), u(rng), u(rng)};
  std::vector<uint16_t> labels(scan.size());
  for (std::size_t j = 0; j < scan.size(); ++j) {
    scan[j] = map[j % map.size()] + Eigen::Vector3f(n(rng), n(rng), n(rng));
    labels[j] = static_cast<uint16_t>(std::vector<int>{0, 10, 30, 40, 48, 50, 70, 72}[j % 8]);
  }
  const MapIndex index(map, 0.2f);
  AccumulationConfig one;
  one.num_threads = 1;
  LabelAccumulator a(index, map.size(), one), b(index, map.size()), c(index, map.size());
  // c: the same votes from matches found beforehand with a larger radius (the fusion stage).
  const ScanMatches matches = matchScan(index, scan, Eigen::Isometry3f::Identity(), 1.f);
  for (int s = 0; s < 3; ++s) {
    a.addScan(scan, Eigen::Isometry3d::Identity(), labels);
    b.addScan(scan, Eigen::Isometry3d::Identity(), labels);
    c.addScan(labels, matches);
  }
  ASSERT_GT(a.associated(), 0u);
  EXPECT_EQ(a.associated(), b.associated());
  EXPECT_EQ(a.associated(), c.associated());
  for (std::size_t i = 0; i < map.size(); ++i) {
    EXPECT_EQ(a.countsOf(i).label, b.countsOf(i).label);
    EXPECT_EQ(a.countsOf(i).count, b.countsOf(i).count);
    EXPECT_EQ(a.countsOf(i).label, c.countsOf(i).label);
    EXPECT_EQ(a.countsOf(i).count, c.countsOf(i).count);
  }
  const ScanMatches narrow = matchScan(index, scan, Eigen::Isometry3f::Identity(), 0.1f);
  EXPECT_THROW(c.addScan(labels, narrow), std::invalid_argument);
  EXPECT_THROW(c.addScan(std::vector<uint16_t>(labels.begin(), labels.end() - 1), matches),
               std::invalid_argument);
}

// Counts are kept only for the map points that get votes, in chunks: they equal counts kept for
// every map point, with the votes added in the same order, across more than one chunk (2^16
// voted points), and the points without votes read as all zero.
TEST(LabelAccumulator, CountsOfVotedPointsOnlyEqualCountsOfEveryPoint) {
  const std::size_t n = 150000;
  std::vector<Eigen::Vector3f> map(n);
  for (std::size_t i = 0; i < n; ++i)
    map[i] = {static_cast<float>(i % 400), static_cast<float>(i / 400), 0.f};
  const MapIndex index(map);
  LabelAccumulator acc(index, n);
  std::vector<LabelCounts> every(n);
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> point(0, n - 1);
  const std::vector<uint16_t> pool = {0, 10, 30, 40, 44, 48, 50, 70, 72, 252, 0xFFFF};
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  for (int s = 0; s < 4; ++s) {
    ScanMatches matches;
    matches.radius_m = 1.f;
    std::vector<uint16_t> labels;
    for (int j = 0; j < 60000; ++j) {
      // Votes on the even points only (odd ones stay unvoted), some points many times.
      const std::size_t m = j % 5 == 0 ? 2 * (static_cast<std::size_t>(j) % 50) : point(rng) & ~1u;
      matches.match.push_back({static_cast<int>(m), 0.f});
      labels.push_back(pool[pick(rng)]);
      every[m].add(labels.back());
    }
    acc.addScan(labels, matches);
  }
  ASSERT_EQ(acc.size(), n);
  std::size_t voted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const LabelCounts& got = acc.countsOf(i);
    EXPECT_EQ(got.label, every[i].label) << i;
    EXPECT_EQ(got.count, every[i].count) << i;
    EXPECT_EQ(got.movable, every[i].movable) << i;
    EXPECT_EQ(got.non_movable, every[i].non_movable) << i;
    voted += every[i].total() > 0;
  }
  EXPECT_GT(voted, std::size_t{1} << 16);  // more than one chunk
  EXPECT_EQ(acc.countsOf(1).total(), 0u);
  std::vector<uint16_t> best(n);
  for (std::size_t i = 0; i < n; ++i) best[i] = every[i].best();
  EXPECT_EQ(acc.labels(), best);
  IwuConfig config;
  config.c_unlabelled = 0.3;
  EXPECT_EQ(iwuConfidences(acc, config), iwuConfidences(every, config));
}
