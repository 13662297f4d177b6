#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <random>

#include "unilips/outputs/boxes/hdbscan.hpp"

namespace unilips::boxes {
namespace {

using Points = std::vector<Eigen::Vector3f>;
constexpr double kInf = std::numeric_limits<double>::infinity();

HdbscanConfig config(int min_cluster_size, int min_samples, double max_edge_m = kInf,
                     bool allow_single_cluster = false) {
  HdbscanConfig c;
  c.min_cluster_size = min_cluster_size, c.min_samples = min_samples;
  c.max_edge_m = max_edge_m, c.allow_single_cluster = allow_single_cluster;
  return c;
}

Points onXAxis(const std::vector<float>& xs) {
  Points p;
  for (float x : xs) p.emplace_back(x, 0.f, 0.f);
  return p;
}

// --- Independent reference: brute-force core distances, O(n^2) Prim, and a top-down condensed
// tree that removes the heaviest minimum-spanning-tree edges from each point set in turn.
float distSq(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  float s = 0;
  for (int d = 0; d < 3; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
  return s;
}

struct RefEdge {
  int a, b;
  float w_sq;
};

std::vector<int> referenceHdbscan(const Points& pts, int mcs, int ms, bool allow_single) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> labels(n, -1);
  if (n < mcs) return labels;
  std::vector<float> core(n);
  for (int i = 0; i < n; ++i) {
    std::vector<float> d(n);
    for (int j = 0; j < n; ++j) d[j] = distSq(pts[i], pts[j]);
    std::sort(d.begin(), d.end());
    core[i] = d[ms - 1];  // the point itself (distance 0) counts
  }
  const auto mreach = [&](int i, int j) {
    return std::max({distSq(pts[i], pts[j]), core[i], core[j]});
  };
  std::vector<RefEdge> mst;
  std::vector<char> in(n, 0);
  std::vector<float> best(n, std::numeric_limits<float>::infinity());
  std::vector<int> from(n, -1);
  for (int it = 0, cur = 0; it < n - 1; ++it) {
    in[cur] = 1;
    int next = -1;
    for (int j = 0; j < n; ++j) {
      if (in[j]) continue;
      if (mreach(cur, j) < best[j]) best[j] = mreach(cur, j), from[j] = cur;
      if (next < 0 || best[j] < best[next]) next = j;
    }
    mst.push_back({from[next], next, best[next]});
    cur = next;
  }
  struct Cl {
    int parent;
    double birth, stab = 0;
    std::vector<int> kids;
  };
  std::vector<Cl> cls{{-1, 0.0}};
  std::vector<int> point_cluster(n, -1);
  std::function<void(std::vector<int>, int)> process = [&](std::vector<int> set, int c) {
    while (true) {
      std::vector<char> member(n, 0);
      for (int p : set) member[p] = 1;
      float wmax = -1;
      for (const auto& e : mst)
        if (member[e.a] && member[e.b]) wmax = std::max(wmax, e.w_sq);
      const double lambda = 1.0 / std::sqrt(static_cast<double>(wmax));
      std::vector<int> root(n);
      std::iota(root.begin(), root.end(), 0);
      std::function<int(int)> find = [&](int x) {
        return root[x] == x ? x : root[x] = find(root[x]);
      };
      for (const auto& e : mst)
        if (member[e.a] && member[e.b] && e.w_sq < wmax) root[find(e.a)] = find(e.b);
      std::vector<std::vector<int>> comps(n);
      for (int p : set) comps[find(p)].push_back(p);
      std::vector<std::vector<int>> large;
      for (auto& comp : comps) {
        if (comp.empty()) continue;
        if (static_cast<int>(comp.size()) >= mcs) {
          large.push_back(comp);
          continue;
        }
        cls[c].stab += comp.size() * (lambda - cls[c].birth);
        for (int p : comp) point_cluster[p] = c;
      }
      if (large.empty()) return;
      if (large.size() == 1) {
        set = large[0];
        continue;
      }
      for (auto& comp : large) {
        cls[c].stab += comp.size() * (lambda - cls[c].birth);
        cls.push_back({c, lambda});
        const int d = static_cast<int>(cls.size()) - 1;
        cls[c].kids.push_back(d);
        process(comp, d);
      }
      return;
    }
  };
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  process(all, 0);
  std::vector<char> sel(cls.size(), 0);
  std::function<double(int)> eom = [&](int c) {
    double sub = 0;
    for (int k : cls[c].kids) sub += eom(k);
    const bool eligible = c != 0 || allow_single;
    if (eligible && (cls[c].kids.empty() || cls[c].stab >= sub)) return sel[c] = 1, cls[c].stab;
    return sub;
  };
  eom(0);
  std::vector<int> owner(cls.size(), -1);
  std::function<void(int, int)> own = [&](int c, int above) {
    owner[c] = above >= 0 ? above : (sel[c] ? c : -1);
    for (int k : cls[c].kids) own(k, owner[c]);
  };
  own(0, -1);
  std::vector<int> renumber(cls.size(), -1);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    if (point_cluster[i] < 0 || owner[point_cluster[i]] < 0) continue;
    int& id = renumber[owner[point_cluster[i]]];
    if (id < 0) id = next++;
    labels[i] = id;
  }
  return labels;
}

// Blobs of different spreads and sizes plus uniform noise.
Points randomScene(std::mt19937& rng, int blobs, int noise) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::uniform_int_distribution<int> count(8, 30);
  Points p;
  for (int b = 0; b < blobs; ++b) {
    const Eigen::Vector3f c(4 * u(rng), 4 * u(rng), u(rng));
    const float spread = 0.2f + 0.5f * std::abs(u(rng));
    for (int i = count(rng); i > 0; --i)
      p.push_back(c + spread * Eigen::Vector3f(u(rng), u(rng), u(rng)));
  }
  for (int i = 0; i < noise; ++i) p.emplace_back(6 * u(rng), 6 * u(rng), 2 * u(rng));
  return p;
}

// --- Hand-computed cases.

// min_samples 2: every core distance is 1 (the nearest other point; counting the point itself).
// A1 = {0,1,2} and A2 = {2+g, 3+g, 4+g} join at g, B = {20..23} joins A at b = 16 - g, the
// outlier 40 (core distance 17) joins at 17. Condensed tree (min_cluster_size 3): the outlier
// falls out of the root, then root -> A and B (born 1/b); A -> A1, A2 (born 1/g), each falling
// apart at lambda 1. Stability(A) = 6 (1/g - 1/b), A1 + A2 = 6 (1 - 1/g):
// g = 2: 2.571 < 3 -> A1, A2 selected; g = 1.5: 3.586 > 2 -> A selected.
Points lineScene(float gap) {
  return onXAxis({0, 1, 2, 2 + gap, 3 + gap, 4 + gap, 20, 21, 22, 23, 40});
}

TEST(HdbscanHandComputed, WideGapSplitsTheLeftGroup) {
  EXPECT_EQ(hdbscan(lineScene(2.f), config(3, 2)),
            (std::vector<int>{0, 0, 0, 1, 1, 1, 2, 2, 2, 2, -1}));
}

TEST(HdbscanHandComputed, NarrowGapKeepsTheLeftGroupWhole) {
  EXPECT_EQ(hdbscan(lineScene(1.5f), config(3, 2)),
            (std::vector<int>{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, -1}));
}

TEST(HdbscanHandComputed, CoreDistanceCountsThePointItself) {
  // Counting only other points, min_samples 2 would give the group ends core distance 2, so A1
  // and A2 would join at distance 2 in one multi-way merge and never split.
  const auto labels = hdbscan(lineScene(2.f), config(3, 2));
  EXPECT_NE(labels[0], labels[3]);
  // min_samples 3 (two other points): ends at 2, A's insides at 1 -> A stays whole.
  EXPECT_EQ(hdbscan(lineScene(2.f), config(3, 3)),
            (std::vector<int>{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, -1}));
}

TEST(HdbscanHandComputed, SingleGroupIsNoiseUnlessSingleClusterAllowed) {
  const Points p = onXAxis({0, 1, 2, 3, 4});
  EXPECT_EQ(hdbscan(p, config(3, 2)), std::vector<int>(5, -1));  // the root is never selected
  EXPECT_EQ(hdbscan(p, config(3, 2, kInf, true)), std::vector<int>(5, 0));
  // Same with a finite max_edge_m and a far point (its own tree, too small to be a cluster).
  const Points q = onXAxis({0, 1, 2, 3, 4, 50});
  EXPECT_EQ(hdbscan(q, config(3, 2, 1.5)), std::vector<int>(6, -1));
  EXPECT_EQ(hdbscan(q, config(3, 2, 1.5, true)), (std::vector<int>{0, 0, 0, 0, 0, -1}));
}

TEST(HdbscanHandComputed, MaxEdgeSeparatesTrees) {
  // Edges of 5 m or longer are not built: two trees, each a candidate cluster.
  const Points p = onXAxis({0, 1, 2, 3, 8, 9, 10, 11});
  EXPECT_EQ(hdbscan(p, config(3, 2, 4.9)), (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(hdbscan(p, config(3, 2, 4.9)), hdbscan(p, config(3, 2)));
}

// --- Synthetic scenes.

TEST(HdbscanScenes, TwoBlobsAndScatteredNoise) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Points p;
  for (const Eigen::Vector3f& c : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(5, 0, 0)})
    while (p.size() < (c.x() == 0 ? 150u : 300u)) {
      const Eigen::Vector3f d(u(rng), u(rng), u(rng));
      if (d.norm() <= 1.f) p.push_back(c + 0.5f * d);
    }
  const std::size_t blobs = p.size();
  while (p.size() < blobs + 20) {  // noise at least 3 m from the blobs and from each other
    const Eigen::Vector3f q(20 * u(rng), 20 * u(rng), 20 * u(rng));
    bool far = (q - Eigen::Vector3f(0, 0, 0)).norm() > 3.5f &&
               (q - Eigen::Vector3f(5, 0, 0)).norm() > 3.5f;
    for (std::size_t k = blobs; k < p.size(); ++k) far = far && (q - p[k]).norm() > 3.f;
    if (far) p.push_back(q);
  }
  const auto labels = hdbscan(p);  // defaults: 1 m edges, min_cluster_size 10, min_samples 5
  for (std::size_t k = 0; k < 150; ++k) ASSERT_EQ(labels[k], 0) << k;
  for (std::size_t k = 150; k < 300; ++k) ASSERT_EQ(labels[k], 1) << k;
  for (std::size_t k = 300; k < p.size(); ++k) ASSERT_EQ(labels[k], -1) << k;
}

// Same partition up to renaming, noise identical.
void expectSamePartition(const std::vector<int>& a, const std::vector<int>& b) {
  ASSERT_EQ(a.size(), b.size());
  std::map<int, int> ab, ba;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i] < 0, b[i] < 0) << i;
    if (a[i] < 0) continue;
    ASSERT_EQ(ab.emplace(a[i], b[i]).first->second, b[i]) << i;
    ASSERT_EQ(ba.emplace(b[i], a[i]).first->second, a[i]) << i;
  }
}

TEST(HdbscanScenes, InvariantToPointOrder) {
  std::mt19937 rng(11);
  const Points p = randomScene(rng, 6, 40);
  for (const auto& cfg : {config(5, 3, 1.0), config(8, 5, kInf), config(5, 1, 0.8, true)}) {
    const auto labels = hdbscan(p, cfg);
    ASSERT_GT(*std::max_element(labels.begin(), labels.end()), 0);  // at least two clusters
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<std::size_t> order(p.size());
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), rng);
      Points q(p.size());
      for (std::size_t k = 0; k < p.size(); ++k) q[k] = p[order[k]];
      const auto shuffled = hdbscan(q, cfg);
      std::vector<int> back(p.size());
      for (std::size_t k = 0; k < p.size(); ++k) back[order[k]] = shuffled[k];
      expectSamePartition(labels, back);
    }
  }
}

TEST(HdbscanScenes, AgreesWithBruteForcePrimReference) {
  std::mt19937 rng(3);
  int clustered = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Points p = randomScene(rng, 1 + trial % 4, 5 + trial % 20);
    const int mcs = 3 + trial % 6, ms = 1 + trial % 5;
    const bool single = trial % 3 == 0;
    const auto expected = referenceHdbscan(p, mcs, ms, single);
    ASSERT_EQ(hdbscan(p, config(mcs, ms, kInf, single)), expected) << "trial " << trial;
    clustered += *std::max_element(expected.begin(), expected.end()) >= 1;
  }
  EXPECT_GE(clustered, 20);  // most trials have several clusters
}

TEST(HdbscanScenes, FiniteMaxEdgeIsExactForFarApartObjects) {
  std::mt19937 rng(5);
  Points p;
  for (int k = 0; k < 3; ++k) {  // three scenes 500 m apart, each several blobs and noise
    Points s = randomScene(rng, 3, 10);
    for (auto& q : s) p.push_back(q + Eigen::Vector3f(500.f * k, 0, 0));
  }
  const auto exact = referenceHdbscan(p, 5, 3, false);
  ASSERT_GE(*std::max_element(exact.begin(), exact.end()), 3);
  EXPECT_EQ(hdbscan(p, config(5, 3, 50.0)), exact);
}

TEST(HdbscanEdgeCases, EmptyAndTinyInputs) {
  EXPECT_TRUE(hdbscan({}).empty());
  EXPECT_EQ(hdbscan(onXAxis({0, 0.1f, 0.2f})), std::vector<int>(3, -1));
  EXPECT_EQ(hdbscan(onXAxis({0, 0.1f, 0.2f}), config(4, 2, kInf, true)), std::vector<int>(3, -1));
  // Duplicate points (core distance 0 with min_samples 1) stay finite and cluster.
  EXPECT_EQ(hdbscan(onXAxis({0, 0, 0, 5, 5, 5}), config(3, 1)),
            (std::vector<int>{0, 0, 0, 1, 1, 1}));
  // Fewer points than min_samples: no core distance, all noise.
  EXPECT_EQ(hdbscan(onXAxis({0, 1, 2}), config(2, 5, kInf, true)), std::vector<int>(3, -1));
}

TEST(HdbscanEdgeCases, RejectsInvalidConfig) {
  const Points p = onXAxis({0, 1, 2});
  EXPECT_THROW(hdbscan(p, config(1, 2)), std::invalid_argument);
  EXPECT_THROW(hdbscan(p, config(3, 0)), std::invalid_argument);
  EXPECT_THROW(hdbscan(p, config(3, 2, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace unilips::boxes
