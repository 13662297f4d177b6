#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "../support/random_cloud.hpp"
#include "unilips/core/map_index.hpp"

using unilips::core::MapIndex;

namespace {

using unilips::test::randomCloud;

// The reference: smallest squared distance, then smallest index, within max_dist.
int bruteNearest(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& q, float max_d) {
  int best = -1;
  float best_d2 = max_d * max_d;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float d2 = (pts[i] - q).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && best < 0)) {
      best = static_cast<int>(i);
      best_d2 = d2;
    }
  }
  return best;
}

std::vector<int> bruteRadius(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& q,
                             float r) {
  std::vector<int> out;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if ((pts[i] - q).squaredNorm() <= r * r) out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace

// nearest() equals brute force for radii below, at and far above the cell size, unbounded,
// and for queries far outside the cloud.
TEST(MapIndex, NearestMatchesBruteForce) {
  const auto pts = randomCloud(20000, 5.f, 1);
  const MapIndex index(pts, 0.3f);
  auto queries = randomCloud(400, 6.f, 2);
  queries.push_back({40.f, -3.f, 1.f});
  queries.push_back({-1000.f, 500.f, 2000.f});
  const float inf = std::numeric_limits<float>::infinity();
  for (const float max_d : {0.05f, 0.1f, 0.3f, 0.45f, 1.f, 3.f, inf}) {
    for (const auto& q : queries) {
      float d2 = -1.f;
      const int got = index.nearest(q, max_d, &d2);
      ASSERT_EQ(got, bruteNearest(pts, q, max_d)) << "max_d " << max_d;
      if (got >= 0) {
        EXPECT_EQ(d2, (pts[static_cast<std::size_t>(got)] - q).squaredNorm());
      }
    }
  }
  EXPECT_EQ(index.size(), pts.size());
}

TEST(MapIndex, RadiusMatchesBruteForce) {
  const auto pts = randomCloud(20000, 5.f, 3);
  const MapIndex index(pts, 0.2f);
  const auto queries = randomCloud(300, 5.5f, 4);
  std::vector<int> got;
  for (const float r : {0.f, 0.1f, 0.2f, 0.35f, 0.9f})
    for (const auto& q : queries) {
      index.radius(q, r, got);
      ASSERT_EQ(got, bruteRadius(pts, q, r)) << "r " << r;
    }
  // A query point that is itself in the cloud finds itself at distance 0.
  index.radius(pts[17], 0.f, got);
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.front(), 17);
}

// countWithin() is the brute-force count capped at max_count, for radii below, at and above the
// cell size; a point exactly at the radius counts; a query that is not finite finds none.
TEST(MapIndex, CountWithinIsTheCappedBruteForceCount) {
  auto pts = randomCloud(5000, 3.f, 9);
  const std::size_t clustered = pts.size();
  for (int k = 0; k < 200; ++k) pts.push_back(pts[7] + Eigen::Vector3f(0.001f * k, 0.f, 0.f));
  const MapIndex index(pts, 0.5f);
  auto queries = randomCloud(300, 3.5f, 10);
  queries.push_back(pts[7]);
  queries.push_back(pts[clustered + 50]);
  for (const float r : {0.f, 0.1f, 0.5f, 1.f, 1.7f})
    for (const std::size_t cap :
         {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{1000}})
      for (const auto& q : queries) {
        const std::size_t want = std::min(cap, bruteRadius(pts, q, r).size());
        ASSERT_EQ(index.countWithin(q, r, cap), want) << "r " << r << " cap " << cap;
      }
  const MapIndex line(std::vector<Eigen::Vector3f>{{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}}, 0.3f);
  EXPECT_EQ(line.countWithin({0.f, 0.f, 0.f}, 1.f, 5), 2u);
  EXPECT_EQ(line.countWithin({0.f, 0.f, 0.f}, 0.999f, 5), 1u);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(line.countWithin({nan, 0.f, 0.f}, 10.f, 5), 0u);
  EXPECT_EQ(line.countWithin({0.f, 0.f, 0.f}, -1.f, 5), 0u);
}

// Equal distances: the smaller index; distance exactly max_dist counts as within.
TEST(MapIndex, TiesAndBoundary) {
  const std::vector<Eigen::Vector3f> pts = {{1.f, 0.f, 0.f}, {-1.f, 0.f, 0.f}, {1.f, 0.f, 0.f}};
  const MapIndex index(pts, 0.3f);
  EXPECT_EQ(index.nearest({0.f, 0.f, 0.f}, 1.f), 0);
  EXPECT_EQ(index.nearest({0.f, 0.f, 0.f}, 0.999f), -1);
  EXPECT_EQ(index.nearest({1.f, 0.f, 0.f}, 0.f), 0);  // duplicates 0 and 2
  EXPECT_EQ(index.nearest({-0.5f, 0.f, 0.f}, 10.f), 1);
  std::vector<int> got;
  index.radius({1.f, 0.f, 0.f}, 0.f, got);
  EXPECT_EQ(got, (std::vector<int>{0, 2}));
}

TEST(MapIndex, EmptyInvalidAndGridAccess) {
  const MapIndex empty(std::vector<Eigen::Vector3f>{});
  EXPECT_EQ(empty.nearest({0.f, 0.f, 0.f}, 100.f), -1);
  std::vector<int> got{1, 2};
  empty.radius({0.f, 0.f, 0.f}, 1.f, got);
  EXPECT_TRUE(got.empty());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(MapIndex({{nan, 0.f, 0.f}}), std::invalid_argument);
  EXPECT_THROW(MapIndex({{0.f, 0.f, 0.f}}, 0.f), std::invalid_argument);
  EXPECT_THROW(MapIndex({{1e7f, 0.f, 0.f}}, 0.1f), std::invalid_argument);
  const MapIndex one({{0.f, 0.f, 0.f}});
  EXPECT_EQ(one.nearest({nan, 0.f, 0.f}, 1.f), -1);
  EXPECT_EQ(one.nearest({0.f, 0.f, 0.f}, -1.f), -1);

  // Cell slots partition the points; neighbour cells include the cell itself.
  const auto pts = randomCloud(2000, 2.f, 5);
  const MapIndex index(pts, 0.5f);
  std::size_t total = 0;
  std::vector<std::pair<uint32_t, uint32_t>> ranges;
  for (std::size_t c = 0; c < index.numCells(); ++c) {
    const auto slots = index.cellSlots(c);
    total += slots.second - slots.first;
    index.neighbourCells(c, ranges);
    EXPECT_NE(std::find(ranges.begin(), ranges.end(), slots), ranges.end());
    for (uint32_t s = slots.first; s < slots.second; ++s)
      EXPECT_EQ(Eigen::Vector3f(index.sortedPoint(s)),
                pts[static_cast<std::size_t>(index.sortedToOriginal(s))]);
  }
  EXPECT_EQ(total, pts.size());
}

// nearestTwo() equals nearest() over all points and over the flagged subset (a subset index),
// for radii below, at and above the cell size, with ties.
TEST(MapIndex, NearestTwoMatchesTwoNearestQueries) {
  auto pts = randomCloud(20000, 5.f, 6);
  for (int i = 0; i < 200; ++i) pts.push_back(pts[static_cast<std::size_t>(37 * i)]);  // ties
  std::vector<uint8_t> flags(pts.size());
  std::mt19937 rng(7);
  for (auto& f : flags) f = rng() % 4 != 0;
  std::vector<Eigen::Vector3f> sub_pts;
  std::vector<int> sub_to_all;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (flags[i]) sub_pts.push_back(pts[i]), sub_to_all.push_back(static_cast<int>(i));
  const MapIndex index(pts, 0.3f), sub(sub_pts, 0.3f);
  auto queries = randomCloud(500, 5.5f, 8);
  for (int i = 0; i < 50; ++i) queries.push_back(pts[static_cast<std::size_t>(53 * i)]);
  for (const float r : {0.f, 0.05f, 0.15f, 0.2f, 0.3f, 0.7f})
    for (const auto& q : queries) {
      float d_all = -1.f, d_sub = -1.f;
      const int all = index.nearest(q, r, &d_all);
      const int s = sub.nearest(q, r, &d_sub);
      {
        const MapIndex::NearestTwo got = index.nearestTwo(q, r, flags);
        ASSERT_EQ(got.all, all) << "r " << r;
        ASSERT_EQ(got.sub, s < 0 ? -1 : sub_to_all[static_cast<std::size_t>(s)]) << "r " << r;
        if (all >= 0) {
          EXPECT_EQ(got.all_d2, d_all);
        }
        if (s >= 0) {
          EXPECT_EQ(got.sub_d2, d_sub);
        }
      }
    }
  EXPECT_THROW(index.nearestTwo(queries[0], 0.2f, {1, 0}), std::invalid_argument);
  EXPECT_EQ(index.nearestTwo(queries[0], std::numeric_limits<float>::quiet_NaN(), flags).all, -1);
}

// Dense clouds use blocks of 4 x 4 x 4 cells, sparse ones a table per cell: both answer as
// brute force, across negative and positive cell coordinates and block borders.
// With a cursor carried from query to query (along a walk, as a scan's points come, and
// between two indexes), every answer equals brute force and the distance is the same.
TEST(MapIndex, NearestWithACursorMatchesBruteForce) {
  const auto pts = randomCloud(20000, 4.f, 21), other_pts = randomCloud(20000, 4.f, 22);
  const MapIndex index(pts, 0.3f), other(other_pts, 0.3f);
  std::vector<Eigen::Vector3f> walk;
  for (int k = 0; k < 3000; ++k)
    walk.emplace_back(-5.f + 0.0035f * k, 2.f * std::sin(0.01f * k), std::cos(0.003f * k));
  MapIndex::Cursor cursor;
  for (std::size_t k = 0; k < walk.size(); ++k) {
    const bool switch_index = k % 97 == 0;  // now and then a query of the other index
    const MapIndex& in = switch_index ? other : index;
    const auto& cloud = switch_index ? other_pts : pts;
    for (const float r : {0.1f, 0.3f, 1.f}) {
      float d2 = -1.f;
      const int got = in.nearest(walk[k], r, &d2, cursor);
      ASSERT_EQ(got, bruteNearest(cloud, walk[k], r)) << k << " r " << r;
      if (got >= 0) {
        EXPECT_EQ(d2, (cloud[static_cast<std::size_t>(got)] - walk[k]).squaredNorm());
      }
    }
  }
}

TEST(MapIndex, DenseAndSparseLayoutsMatchBruteForce) {
  for (const float half : {3.f, 300.f}) {  // about 50 vs far below 1 point per block
    const auto pts = randomCloud(5000, half, 12);
    const MapIndex index(pts, 0.3f);
    auto queries = randomCloud(300, half, 13);
    for (int i = 0; i < 100; ++i) queries.push_back(pts[static_cast<std::size_t>(41 * i)]);
    std::vector<int> got;
    for (const float r : {0.1f, 0.3f, 1.f, 2.5f})
      for (const auto& q : queries) {
        ASSERT_EQ(index.nearest(q, r), bruteNearest(pts, q, r)) << half << " " << r;
        index.radius(q, r, got);
        ASSERT_EQ(got, bruteRadius(pts, q, r)) << half << " " << r;
      }
  }
}

// Searches that go past the 27 cells around the query's cell (nothing within one cell; the
// blocked index then visits 4 x 4 x 4-cell blocks nearest first): queries 0.3-1.2 m above a
// ground plane and among posts, across block borders and negative coordinates, and
// equal distances in different blocks (the smaller index wins), all as brute force.
TEST(MapIndex, NearestBeyondTheNeighbourCellsMatchesBruteForce) {
  std::vector<Eigen::Vector3f> pts;
  for (int x = -60; x < 60; ++x)  // a ground plane, 0.1 m spacing, about 90 points a block
    for (int y = -60; y < 60; ++y) pts.emplace_back(0.1f * x + 0.013f, 0.1f * y - 0.021f, -1.7f);
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-6.f, 6.f), h(-1.7f, 1.5f);
  for (int i = 0; i < 30; ++i) {  // posts, 0.1 m spacing up to 1.5 m
    const float x = u(rng), y = u(rng);
    for (int k = 0; k < 32; ++k) pts.emplace_back(x, y, -1.6f + 0.1f * k);
  }
  // Exactly 0.5 m from the first query (binary fractions: no rounding), in different blocks.
  const Eigen::Vector3f tie_a(2.375f, -2.625f, 0.75f), tie_b(2.375f, -2.625f, -0.25f);
  pts.push_back(tie_b);
  pts.push_back(tie_a);
  const MapIndex index(pts, 0.3f);
  std::vector<Eigen::Vector3f> queries = {{2.375f, -2.625f, 0.25f}};
  std::uniform_real_distribution<float> above(-1.4f, -0.5f);
  for (int i = 0; i < 600; ++i) queries.emplace_back(u(rng), u(rng), above(rng));
  for (int i = 0; i < 300; ++i) queries.emplace_back(u(rng), u(rng), h(rng) + 0.5f);
  std::size_t beyond = 0;
  for (const float max_d : {0.5f, 1.f, 1.3f})
    for (const auto& q : queries) {
      float d2 = -1.f;
      const int got = index.nearest(q, max_d, &d2);
      ASSERT_EQ(got, bruteNearest(pts, q, max_d)) << "max_d " << max_d << " at " << q.transpose();
      if (got >= 0) beyond += d2 > 0.09f;
    }
  EXPECT_EQ(index.nearest(queries[0], 1.f), static_cast<int>(pts.size()) - 2);  // tie_b
  EXPECT_GT(beyond, queries.size() / 2);  // most answers lie past the neighbour cells
}

// The records are sorted in place by (cell, input index): the slot order equals an independent
// sort of the input indices by cell coordinates (x, then y, then z) and index, duplicates and
// negative coordinates included; a Use::grid_walk index has the same grid and refuses queries.
TEST(MapIndex, SlotOrderIsCellThenIndexAndGridWalkIndexSharesIt) {
  auto pts = randomCloud(5000, 2.f, 7);
  for (int k = 0; k < 200; ++k) pts.push_back(pts[static_cast<std::size_t>(k * 13)]);  // duplicates
  const float cell = 0.3f;
  const MapIndex index(pts, cell);
  const MapIndex walk(pts, cell, MapIndex::Use::grid_walk);
  const double inv = 1.f / cell;  // as the index computes cell coordinates
  const auto coord = [&](float v) { return static_cast<long>(std::floor(v * inv)); };
  std::vector<std::array<long, 4>> ref;
  for (std::size_t i = 0; i < pts.size(); ++i)
    ref.push_back({coord(pts[i].x()), coord(pts[i].y()), coord(pts[i].z()), static_cast<long>(i)});
  std::sort(ref.begin(), ref.end());
  ASSERT_EQ(index.size(), ref.size());
  std::size_t cells = 0;
  for (std::size_t s = 0; s < ref.size(); ++s) {
    ASSERT_EQ(index.sortedToOriginal(s), ref[s][3]) << "slot " << s;
    EXPECT_EQ(index.sortedPoint(s), pts[static_cast<std::size_t>(ref[s][3])]);
    if (s == 0 || !std::equal(ref[s].begin(), ref[s].begin() + 3, ref[s - 1].begin())) ++cells;
  }
  EXPECT_EQ(index.numCells(), cells);
  ASSERT_EQ(walk.numCells(), index.numCells());
  EXPECT_EQ(walk.cellKeys(), index.cellKeys());
  for (std::size_t c = 0; c < index.numCells(); ++c)
    EXPECT_EQ(walk.cellSlots(c), index.cellSlots(c));
  for (std::size_t s = 0; s < index.size(); ++s)
    ASSERT_EQ(walk.sortedToOriginal(s), index.sortedToOriginal(s));
  std::vector<int> out;
  std::vector<std::pair<uint32_t, uint32_t>> around;
  EXPECT_THROW(walk.nearest(pts[0], 1.f), std::logic_error);
  EXPECT_THROW(walk.radius(pts[0], 1.f, out), std::logic_error);
  EXPECT_THROW(walk.nearestTwo(pts[0], 1.f, std::vector<uint8_t>(pts.size(), 1)), std::logic_error);
  EXPECT_THROW(walk.neighbourCells(0, around), std::logic_error);
  EXPECT_EQ(index.nearest(pts[0], 0.f), 0);  // its duplicate at index 0 wins the tie
}
