#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "unilips/eval/dynamic_map.hpp"

namespace {

using Eigen::Vector3f;
using unilips::eval::associatedAccuracyPct;
using unilips::eval::evaluateDynamicMap;
using unilips::eval::harmonicAccuracyPct;
using Cloud = std::vector<Vector3f>;

// 4 static points on y = 0, 4 dynamic points on y = 5.
struct GtMap {
  Cloud points{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0},
               {0, 5, 0}, {1, 5, 0}, {2, 5, 0}, {3, 5, 0}};
  std::vector<uint8_t> dynamic{0, 0, 0, 0, 1, 1, 1, 1};
};

TEST(EvaluateDynamicMap, HandBuiltMap) {
  const GtMap gt;
  // Keeps static 0 (1 cm away) and 1 (3 cm); static 2 only has a point 20 cm away; static 3
  // nothing. Keeps dynamic 1 (2 cm), so 3 of 4 dynamic points are removed.
  const Cloud out{{0, 0, 0.01f}, {1.03f, 0, 0}, {2.2f, 0, 0}, {1, 5, 0.02f}, {10, 10, 10}};
  const auto s = evaluateDynamicMap(gt.points, gt.dynamic, out);
  EXPECT_EQ(s.static_total, 4);
  EXPECT_EQ(s.static_kept, 2);
  EXPECT_EQ(s.dynamic_total, 4);
  EXPECT_EQ(s.dynamic_removed, 3);
  EXPECT_DOUBLE_EQ(s.sa_pct, 50.0);
  EXPECT_DOUBLE_EQ(s.da_pct, 75.0);
  EXPECT_DOUBLE_EQ(s.aa_pct, std::sqrt(50.0 * 75.0));
  EXPECT_DOUBLE_EQ(s.ha_pct, 60.0);  // 2 * 50 * 75 / 125

  // A wider threshold also keeps static 2.
  const auto wide = evaluateDynamicMap(gt.points, gt.dynamic, out, 0.25);
  EXPECT_DOUBLE_EQ(wide.sa_pct, 75.0);
  EXPECT_DOUBLE_EQ(wide.da_pct, 75.0);
  EXPECT_DOUBLE_EQ(wide.aa_pct, 75.0);
  EXPECT_DOUBLE_EQ(wide.ha_pct, 75.0);
}

// Scored in parts (one point at a time, two sets against one map) as scored whole.
TEST(DynamicMapScorer, PartsAddUpToTheWholeScore) {
  const GtMap gt;
  const Cloud out{{0, 0, 0.01f}, {1.03f, 0, 0}, {2.2f, 0, 0}, {1, 5, 0.02f}, {10, 10, 10}};
  const unilips::eval::DynamicMapScorer scorer(out);
  unilips::eval::MapScores parts, statics;
  for (std::size_t i = 0; i < gt.points.size(); ++i) {
    scorer.add({gt.points[i]}, {gt.dynamic[i]}, parts);
    if (!gt.dynamic[i]) scorer.add({gt.points[i]}, {0}, statics);
  }
  EXPECT_EQ(parts.static_kept, 2);
  EXPECT_EQ(parts.dynamic_removed, 3);
  EXPECT_DOUBLE_EQ(parts.sa_pct, 50.0);
  EXPECT_DOUBLE_EQ(parts.da_pct, 75.0);
  EXPECT_DOUBLE_EQ(parts.ha_pct, 60.0);
  EXPECT_DOUBLE_EQ(statics.sa_pct, 50.0);
  EXPECT_DOUBLE_EQ(statics.da_pct, 100.0);  // no dynamic points: the empty-class rule
  EXPECT_THROW(scorer.add({gt.points[0]}, {}, parts), std::invalid_argument);
  EXPECT_THROW(unilips::eval::DynamicMapScorer(out, -1.0), std::invalid_argument);
}

// Against a brute-force count on a random map: a ground-truth point is kept when some map point
// lies within min_dis_m ((p - q).squaredNorm() <= min_dis_m^2, in float), including points set
// exactly at the threshold along an axis and points in the cells around their own.
TEST(DynamicMapScorer, EqualsBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> coordinate(-3.f, 3.f), step(-0.08f, 0.08f);
  Cloud map(4000);
  for (auto& p : map) p = Vector3f(coordinate(rng), coordinate(rng), coordinate(rng));
  Cloud gt;
  std::vector<uint8_t> dynamic;
  for (int k = 0; k < 3000; ++k) {
    const Vector3f& near = map[static_cast<std::size_t>(k) % map.size()];
    gt.push_back(k % 3 == 0   ? Vector3f(coordinate(rng), coordinate(rng), coordinate(rng))
                 : k % 3 == 1 ? near + Vector3f(step(rng), step(rng), step(rng))
                              : near + Vector3f(0.1f, 0.f, 0.f));  // at the threshold or just past
    dynamic.push_back(k % 2);
  }
  const float r = 0.1f;
  int64_t static_kept = 0, dynamic_removed = 0, kept_total = 0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    bool kept = false;
    for (const auto& q : map) kept = kept || (q - gt[i]).squaredNorm() <= r * r;
    kept_total += kept;
    if (dynamic[i])
      dynamic_removed += !kept;
    else
      static_kept += kept;
  }
  ASSERT_GT(kept_total, 1000);  // both outcomes well represented
  ASSERT_LT(kept_total, 2500);
  unilips::eval::MapScores s;
  unilips::eval::DynamicMapScorer(map, r).add(gt, dynamic, s);
  EXPECT_EQ(s.static_kept, static_kept);
  EXPECT_EQ(s.dynamic_removed, dynamic_removed);
}

TEST(EvaluateDynamicMap, ExtremeMaps) {
  const GtMap gt;
  // Output = GT: everything kept -> SA 100, DA 0, AA 0, HA 0.
  const auto same = evaluateDynamicMap(gt.points, gt.dynamic, gt.points);
  EXPECT_DOUBLE_EQ(same.sa_pct, 100.0);
  EXPECT_DOUBLE_EQ(same.da_pct, 0.0);
  EXPECT_DOUBLE_EQ(same.aa_pct, 0.0);
  EXPECT_DOUBLE_EQ(same.ha_pct, 0.0);
  // Empty output: everything removed -> SA 0, DA 100.
  const auto none = evaluateDynamicMap(gt.points, gt.dynamic, {});
  EXPECT_DOUBLE_EQ(none.sa_pct, 0.0);
  EXPECT_DOUBLE_EQ(none.da_pct, 100.0);
  EXPECT_DOUBLE_EQ(none.ha_pct, 0.0);
  // Only the dynamic points kept: SA = DA = 0 -> HA defined as 0.
  const Cloud dyn_only(gt.points.begin() + 4, gt.points.end());
  const auto worst = evaluateDynamicMap(gt.points, gt.dynamic, dyn_only);
  EXPECT_DOUBLE_EQ(worst.sa_pct, 0.0);
  EXPECT_DOUBLE_EQ(worst.da_pct, 0.0);
  EXPECT_DOUBLE_EQ(worst.ha_pct, 0.0);
  EXPECT_DOUBLE_EQ(worst.aa_pct, 0.0);
}

TEST(EvaluateDynamicMap, EmptyClassScoresHundred) {
  const Cloud gt{{0, 0, 0}, {1, 0, 0}};
  const auto s = evaluateDynamicMap(gt, {0, 0}, Cloud{{0, 0, 0}});
  EXPECT_EQ(s.dynamic_total, 0);
  EXPECT_DOUBLE_EQ(s.sa_pct, 50.0);
  EXPECT_DOUBLE_EQ(s.da_pct, 100.0);  // no dynamic GT points: rule -> 100
  const auto e = evaluateDynamicMap({}, {}, Cloud{{0, 0, 0}});
  EXPECT_DOUBLE_EQ(e.sa_pct, 100.0);
  EXPECT_DOUBLE_EQ(e.da_pct, 100.0);
  EXPECT_DOUBLE_EQ(e.ha_pct, 100.0);
}

TEST(EvaluateDynamicMap, InvalidInputs) {
  EXPECT_THROW(evaluateDynamicMap(Cloud{{0, 0, 0}}, {}, {}), std::invalid_argument);
  EXPECT_THROW(evaluateDynamicMap({}, {}, {}, -0.1), std::invalid_argument);
}

TEST(DynamicMapFormula, PublishedKitti00Figures) {
  // METRICS.md (SA / DA / AA), rounded to 0.01 as published.
  struct Row {
    double sa, da, aa;
  };
  for (const Row r : {Row{98.47, 98.65, 98.56}, Row{96.76, 90.68, 93.67}, Row{68.05, 99.69, 82.37},
                      Row{66.70, 98.54, 81.07}, Row{99.44, 41.53, 64.26}})
    EXPECT_NEAR(associatedAccuracyPct(r.sa, r.da), r.aa, 0.01) << r.sa << " / " << r.da;
  EXPECT_NEAR(harmonicAccuracyPct(98.47, 98.65), 98.56, 0.01);
  EXPECT_DOUBLE_EQ(harmonicAccuracyPct(0.0, 0.0), 0.0);
}

}  // namespace
