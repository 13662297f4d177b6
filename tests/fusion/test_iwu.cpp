#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "unilips/fusion/iwu.hpp"

using namespace unilips::fusion;

namespace {

LabelCounts votes(int movable, int non_movable) {
  LabelCounts c;
  for (int k = 0; k < movable; ++k) c.add(10);
  for (int k = 0; k < non_movable; ++k) c.add(50);
  return c;
}

// Three map points with 3:1 votes, none, and 0:2 votes (confidences 0.75, c_unlabelled, 1).
struct ThreeMapPoints {
  std::vector<Eigen::Vector3f> map = {{10, 0, 0}, {10, 5, 0}, {0, 20, 0}};
  MapIndex index{map};
  std::vector<LabelCounts> counts = {votes(3, 1), votes(0, 0), votes(0, 2)};
};

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// The paper's update, as the reference.
double inUpdate(double p, double r_star, double c) {
  return 0.7 * p + 0.3 * r_star * (1 + c);
}
double outUpdate(double p, double r_star, double c) {
  return 0.7 * p + 0.3 * (1 - r_star) * (1 - c);
}

}  // namespace

TEST(Iwu, ConfidenceFromCounts) {
  EXPECT_DOUBLE_EQ(confidenceOf(votes(3, 1), 0.5), 0.75);
  EXPECT_DOUBLE_EQ(confidenceOf(votes(1, 3), 0.5), 0.75);
  EXPECT_DOUBLE_EQ(confidenceOf(votes(2, 2), 0.5), 0.5);
  EXPECT_DOUBLE_EQ(confidenceOf(votes(0, 4), 0.5), 1.0);
  EXPECT_DOUBLE_EQ(confidenceOf(votes(0, 0), 0.5), 0.5);
  EXPECT_DOUBLE_EQ(confidenceOf(votes(0, 0), 0.2), 0.2);
  LabelCounts moving;  // moving-* ids count as movable
  moving.add(252);
  moving.add(40);
  moving.add(254);
  EXPECT_DOUBLE_EQ(confidenceOf(moving, 0.5), 2.0 / 3.0);
}

// Both branches by hand, r* below and beyond r_max, and a sequence of three scans.
TEST(Iwu, HandComputedUpdatesAndSequence) {
  const ThreeMapPoints m;
  const auto& [map, index, counts] = m;
  IwuConfig config;
  config.initial_p = 0.4;
  config.r_max_m = 15;  // r* = 1 at 10 m, 15 / 20 = 0.75 at 20 m
  StaticProbability iwu(map, index, counts, config);
  EXPECT_FLOAT_EQ(iwu.confidence()[0], 0.75f);
  EXPECT_FLOAT_EQ(iwu.confidence()[1], 0.5f);
  // Scan 1 (sensor at the origin): map 0 observed at 0.1 m (in), map 1's nearest scan point at
  // 0.5 m (else), map 2 observed at range 20 (in, r* = 0.75).
  iwu.addScan({{10.1f, 0, 0}, {10, 5.5f, 0}, {0, 20, 0.2f}}, at(0, 0, 0));
  double p0 = inUpdate(0.4, 1, 0.75), p1 = outUpdate(0.4, 1, 0.5);
  double p2 = inUpdate(0.4, 15 / std::hypot(20.0, 0.2), 1.0);
  EXPECT_NEAR(iwu.probability()[0], p0, 1e-6);  // 0.805
  EXPECT_NEAR(iwu.probability()[1], p1, 1e-6);  // 0.28
  EXPECT_NEAR(iwu.probability()[2], p2, 1e-6);
  EXPECT_EQ(iwu.lastScan().in, 2u);
  EXPECT_EQ(iwu.lastScan().out, 1u);
  // Scan 2, sensor at (0, 0, 5) in the world: map 2 at range 20.6 (else branch at 0.4 m),
  // map 0 unobserved (its nearest scan point is 1.2 m away: beyond else_search_m).
  iwu.addScan({{0, 20, -4.6f}, {10, 1.2f, -5}}, at(0, 0, 5));
  p2 = outUpdate(p2, 15 / Eigen::Vector3d(0, 20, -4.6f).norm(), 1.0);
  EXPECT_NEAR(iwu.probability()[0], p0, 1e-6);
  EXPECT_NEAR(iwu.probability()[2], p2, 1e-6);
  // Scan 3: map 0 in again at 30 m range (sensor at (-20, 0, 0)): r* = 0.5.
  iwu.addScan({{30, 0, 0.05f}}, at(-20, 0, 0));
  p0 = inUpdate(p0, 15 / std::hypot(30.0, 0.05), 0.75);
  EXPECT_NEAR(iwu.probability()[0], p0, 1e-6);
  EXPECT_NEAR(iwu.probability()[1], p1, 1e-6);
  EXPECT_EQ(iwu.isStatic(), (std::vector<uint8_t>{1, 0, 1}));  // p2 = 0.511
  EXPECT_THROW(StaticProbability(map, index, std::vector<LabelCounts>{}), std::invalid_argument);
  EXPECT_THROW(StaticProbability(map, index, std::vector<float>{}), std::invalid_argument);
}

// Built from the confidences (the counts freed first), f_IWU is the same: same confidences,
// same probabilities after the same scans.
TEST(Iwu, BuiltFromConfidencesEqualsBuiltFromCounts) {
  const ThreeMapPoints m;
  const auto& [map, index, counts] = m;
  IwuConfig config;
  config.c_unlabelled = 0.3;
  StaticProbability a(map, index, counts, config);
  StaticProbability b(map, index, iwuConfidences(counts, config), config);
  EXPECT_EQ(a.confidence(), b.confidence());
  EXPECT_FLOAT_EQ(b.confidence()[1], 0.3f);  // no votes: c_unlabelled
  for (const float y : {0.f, 5.f, 20.f}) {
    const Eigen::Isometry3d T(Eigen::Translation3d(0, y, 0));
    a.addScan({{10, 0.05f - y, 0}, {0, 20.2f - y, 0}}, T);
    b.addScan({{10, 0.05f - y, 0}, {0, 20.2f - y, 0}}, T);
    EXPECT_EQ(a.probability(), b.probability());
  }
  EXPECT_NE(b.probability()[0], static_cast<float>(config.initial_p));  // the scans updated it
}

// Several scan points on one map point: one update per scan (the in-branch and the nearest scan
// point represent it), or one per scan point in order.
TEST(Iwu, UpdatesPerMapPointOrPerScanPoint) {
  const std::vector<Eigen::Vector3f> map = {{10, 0, 0}};
  const MapIndex index(map);
  const std::vector<LabelCounts> counts = {votes(0, 1)};
  IwuConfig per_map;
  per_map.initial_p = 0;  // the hand computation starts from 0
  per_map.r_max_m = 5;    // r* = 5 / range: the representative's range matters
  IwuConfig per_point = per_map;
  per_point.one_update_per_map_point_per_scan = false;
  StaticProbability a(map, index, counts, per_map), b(map, index, counts, per_point);
  // Scan points: else (0.6 m), in at 0.2 m (range 10.2), in at 0.05 m (range 9.95).
  const std::vector<Eigen::Vector3f> scan = {{10.6f, 0, 0}, {10.2f, 0, 0}, {9.95f, 0, 0}};
  a.addScan(scan, at(0, 0, 0));
  b.addScan(scan, at(0, 0, 0));
  EXPECT_NEAR(a.probability()[0], inUpdate(0, 5 / 9.95, 1), 1e-6);
  double p = outUpdate(0, 5 / 10.6, 1);
  p = inUpdate(p, 5 / 10.2, 1);
  p = inUpdate(p, 5 / 9.95, 1);
  EXPECT_NEAR(b.probability()[0], p, 1e-6);
  EXPECT_EQ(a.lastScan().in, 1u);
  EXPECT_EQ(b.lastScan().in + b.lastScan().out, 3u);
}

// Matches found beforehand (the fusion stage's shared search, here with a larger radius) give
// bit-identical probabilities, for both update rules.
TEST(Iwu, PrecomputedMatchesGiveTheSameUpdates) {
  std::vector<Eigen::Vector3f> map, scan;
  for (int i = 0; i < 400; ++i) map.emplace_back(5.f + 0.05f * (i % 20), 0.1f * (i / 20), 0.f);
  for (int j = 0; j < 900; ++j) scan.emplace_back(4.f + 0.03f * (j % 60), 0.13f * (j / 60), 0.1f);
  const MapIndex index(map);
  std::vector<LabelCounts> counts(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) counts[i] = votes(static_cast<int>(i % 3), 2);
  for (const bool per_map : {true, false}) {
    IwuConfig c;
    c.one_update_per_map_point_per_scan = per_map;
    StaticProbability a(map, index, counts, c), b(map, index, counts, c);
    const Eigen::Isometry3d T = at(0.3, -0.2, 0);
    const ScanMatches m =
        matchScan(index, scan, T.cast<float>(), StaticProbability::searchRadius(c) + 1.f);
    for (int s = 0; s < 3; ++s) {
      a.addScan(scan, T);
      b.addScan(scan, T, m);
    }
    EXPECT_EQ(a.probability(), b.probability());
    EXPECT_EQ(a.lastScan().in, b.lastScan().in);
    EXPECT_EQ(a.lastScan().out, b.lastScan().out);
    const ScanMatches narrow = matchScan(index, scan, T.cast<float>(), 0.3f);
    EXPECT_THROW(b.addScan(scan, T, narrow), std::invalid_argument);
  }
}

// The representative of each map point (in-branch first, then nearer, then the smaller scan
// index) is picked in parallel: over 40,000 scan points in chunks on several threads, with many
// exact distance ties, the probabilities equal a serial pass in scan-point order.
TEST(Iwu, ParallelRepresentativesEqualASerialPass) {
  std::vector<Eigen::Vector3f> map, scan;
  for (int i = 0; i < 2000; ++i) map.emplace_back(2.f + 0.5f * (i % 50), 0.5f * (i / 50), 0.f);
  // Scan points on a 0.125 m lattice offset by half a step: four nearest to each map point at
  // the same distance, others in and out of the 0.3 m branch, some beyond the 1 m search.
  for (int j = 0; j < 40000; ++j)
    scan.emplace_back(1.5625f + 0.125f * (j % 200), -0.4375f + 0.125f * (j / 200), 0.f);
  // Map points above the lattice whose scan points lie 0.5 and 0.7 m off: else-branch updates.
  for (int i = 0; i < 100; ++i) {
    map.emplace_back(2.f + 2.f * i, -3.f, 5.f);
    scan.emplace_back(2.f + 2.f * i, -3.f, 5.7f);
    scan.emplace_back(2.f + 2.f * i, -3.f, 5.5f);
  }
  const MapIndex index(map);
  std::vector<LabelCounts> counts(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) counts[i] = votes(static_cast<int>(i % 4), 1);
  IwuConfig c;
  c.r_max_m = 10;  // r* varies with the representative's range
  StaticProbability iwu(map, index, counts, c);
  const Eigen::Isometry3d T = at(0, 0, 0);  // exact lattice distances: ties
  const ScanMatches m = matchScan(index, scan, T.cast<float>(), StaticProbability::searchRadius(c));
  // The reference: the best scan point per map point, scan points visited in order.
  std::vector<int> best(map.size(), -1);
  const float corr2 = 0.3f * 0.3f;
  for (std::size_t j = 0; j < scan.size(); ++j) {
    const int i = m.within(j, 1.f);
    if (i < 0) continue;
    const int k = best[static_cast<std::size_t>(i)];
    const float d2 = m.match[j].distance_sq;
    const bool in = d2 <= corr2;
    if (k < 0) {
      best[static_cast<std::size_t>(i)] = static_cast<int>(j);
      continue;
    }
    const float dk = m.match[static_cast<std::size_t>(k)].distance_sq;
    if ((in && !(dk <= corr2)) || (in == (dk <= corr2) && d2 < dk))
      best[static_cast<std::size_t>(i)] = static_cast<int>(j);
  }
  std::size_t ties = 0;
  for (std::size_t j = 0; j < scan.size(); ++j) {
    const int i = m.within(j, 1.f);
    if (i >= 0 && best[static_cast<std::size_t>(i)] != static_cast<int>(j) &&
        m.match[j].distance_sq == m.match[static_cast<std::size_t>(best[i])].distance_sq)
      ++ties;
  }
  ASSERT_GT(ties, 1000u);  // the order among equal distances is exercised
  for (int s = 0; s < 2; ++s) iwu.addScan(scan, T, m);
  std::size_t in = 0, out = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const double conf = confidenceOf(counts[i], c.c_unlabelled);
    double p = c.initial_p;
    if (best[i] >= 0) {
      const auto j = static_cast<std::size_t>(best[i]);
      const double r = scan[j].cast<double>().norm();
      const double r_star = r > c.r_max_m ? c.r_max_m / r : 1.0;
      const bool is_in = m.match[j].distance_sq <= corr2;
      for (int k = 0; k < 2; ++k)
        p = static_cast<float>(is_in ? inUpdate(p, r_star, conf) : outUpdate(p, r_star, conf));
      ++(is_in ? in : out);
    }
    // 1e-6: the arithmetic's last bits; a tied candidate at another range differs by ~1e-3.
    ASSERT_NEAR(iwu.probability()[i], p, 1e-6) << i;
  }
  EXPECT_EQ(iwu.lastScan().in, in);
  EXPECT_EQ(iwu.lastScan().out, out);
  EXPECT_GT(in, 500u);
  EXPECT_EQ(out, 100u);
}

namespace unilips::fusion {
namespace {

TEST(DropShortLivedMovable, OnlyMovableStaticPointsSeenByFewScans) {
  const std::vector<uint16_t> labels = {10, 10, 30, 50, 40, 252, 0};  // car, car, person, ...
  const std::vector<uint32_t> seen = {1, 9, 2, 1, 1, 2, 1};
  std::vector<uint8_t> is_static = {1, 1, 1, 1, 1, 1, 1};
  EXPECT_EQ(dropShortLivedMovable(labels, seen, 2, is_static), 3u);
  EXPECT_EQ(is_static, (std::vector<uint8_t>{0, 1, 0, 1, 1, 0, 1}));  // building, road, 0 stay
  std::vector<uint8_t> off = {1, 1, 1, 1, 1, 1, 1};
  EXPECT_EQ(dropShortLivedMovable(labels, seen, 0, off), 0u);
  std::vector<uint8_t> already = {0, 1, 1, 1, 1, 1, 1};
  EXPECT_EQ(dropShortLivedMovable(labels, seen, 2, already), 2u);  // counts only new drops
  std::vector<uint8_t> wrong(3, 1);
  EXPECT_THROW(dropShortLivedMovable(labels, seen, 2, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace unilips::fusion
