#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "unilips/fusion/propagation.hpp"

using namespace unilips::fusion;

namespace {

// Clusters far apart (> r) so that each is an independent hand-computed case.
struct Scene {
  std::vector<Eigen::Vector3f> pts;
  std::vector<uint16_t> labels;
  std::size_t add(const Eigen::Vector3f& p, uint16_t l) {
    pts.push_back(p);
    labels.push_back(l);
    return pts.size() - 1;
  }
};

}  // namespace

// w = exp(-d^2 / (2 sigma^2)), sigma = r / 2 = 0.1 m: w(0.05) = exp(-0.125) = 0.8825,
// w(0.1) = exp(-0.5) = 0.6065, w(0.15) = exp(-1.125) = 0.3247.
TEST(Propagation, HandComputedCases) {
  Scene s;
  // 1: an unlabelled point, one road neighbour at 0.05 (0.8825) vs two buildings at 0.15
  //    (0.649): road. 2: the same with three buildings (0.974): building.
  const Eigen::Vector3f c1(0, 0, 0), c2(10, 0, 0);
  const auto a = s.add(c1, 0);
  s.add(c1 + Eigen::Vector3f(0.05f, 0, 0), 40);
  s.add(c1 + Eigen::Vector3f(-0.15f, 0, 0), 50);
  s.add(c1 + Eigen::Vector3f(0, 0.15f, 0), 50);
  const auto b = s.add(c2, 0);
  s.add(c2 + Eigen::Vector3f(0.05f, 0, 0), 40);
  s.add(c2 + Eigen::Vector3f(-0.15f, 0, 0), 50);
  s.add(c2 + Eigen::Vector3f(0, 0.15f, 0), 50);
  s.add(c2 + Eigen::Vector3f(0, -0.15f, 0), 50);
  // 3: a tie (two neighbours at exactly the same distance): the smaller label id.
  const Eigen::Vector3f c3(20, 0, 0);
  const auto t = s.add(c3, 0);
  const auto t50 = s.add(c3 + Eigen::Vector3f(0, 0.1f, 0), 50);
  s.add(c3 + Eigen::Vector3f(0, -0.1f, 0), 40);
  // 4: a labelled point (self weight 1) overruled by three neighbours at 0.05 (2.65).
  const Eigen::Vector3f c4(30, 0, 0);
  const auto o = s.add(c4, 40);
  s.add(c4 + Eigen::Vector3f(0.05f, 0, 0), 50);
  s.add(c4 + Eigen::Vector3f(-0.05f, 0, 0), 50);
  s.add(c4 + Eigen::Vector3f(0, 0.05f, 0), 50);
  // 5: labels 0 and 0xFFFF never vote; points whose neighbours are all unlabelled keep theirs.
  const Eigen::Vector3f c5(40, 0, 0);
  const auto k = s.add(c5, 40);
  const auto z = s.add(c5 + Eigen::Vector3f(0.05f, 0, 0), 0);
  const auto m = s.add(c5 + Eigen::Vector3f(-0.05f, 0, 0), 0xFFFF);
  s.add(c5 + Eigen::Vector3f(0, 0.05f, 0), 0xFFFF);
  const Eigen::Vector3f c6(50, 0, 0);
  const auto lone = s.add(c6, 0xFFFF);
  const auto lone0 = s.add(c6 + Eigen::Vector3f(0.1f, 0, 0), 0);
  // 6: a point beyond r (0.25 m) does not vote; Jacobi: the chain 40 - 0 - 0 at 0.15 m steps
  //    fills only the middle point.
  const Eigen::Vector3f c7(60, 0, 0);
  s.add(c7, 40);
  const auto mid = s.add(c7 + Eigen::Vector3f(0.15f, 0, 0), 0);
  const auto end = s.add(c7 + Eigen::Vector3f(0.3f, 0, 0), 0);
  const auto far = s.add(c7 + Eigen::Vector3f(0, 0.25f, 0), 0);

  const auto out = propagate(s.pts, s.labels);
  EXPECT_EQ(out[a], 40);
  EXPECT_EQ(out[b], 50);
  EXPECT_EQ(out[t], 40);
  EXPECT_EQ(out[t50], 50);  // self 1 vs exp(-2) for 40
  EXPECT_EQ(out[o], 50);
  EXPECT_EQ(out[k], 40);
  EXPECT_EQ(out[z], 40);
  EXPECT_EQ(out[m], 40);
  EXPECT_EQ(out[lone], 0xFFFF);
  EXPECT_EQ(out[lone0], 0);
  EXPECT_EQ(out[mid], 40);
  EXPECT_EQ(out[end], 0);
  EXPECT_EQ(out[far], 0);
  EXPECT_EQ(propagate(s.pts, MapIndex(s.pts), s.labels), out);
  EXPECT_THROW(propagate(s.pts, {1, 2}), std::invalid_argument);
  EXPECT_THROW(propagate(s.pts, MapIndex(s.pts), {1, 2}), std::invalid_argument);
  EXPECT_THROW(propagate(s.pts, MapIndex({s.pts[0]}), s.labels), std::invalid_argument);
  EXPECT_THROW(propagate(s.pts, MapIndex(s.pts, 0.3f, MapIndex::Use::grid_walk), s.labels),
               std::logic_error);
  // 250 km out: inside a 0.3 m index's range, outside the 0.2 m grid's; both forms refuse it.
  std::vector<Eigen::Vector3f> far_pts = {{250e3f, 0.f, 0.f}, {250e3f, 0.1f, 0.f}};
  EXPECT_THROW(propagate(far_pts, {40, 0}), std::invalid_argument);
  EXPECT_THROW(propagate(far_pts, MapIndex(far_pts), {40, 0}), std::invalid_argument);
  PropagationConfig bad;
  bad.radius_m = 0;
  EXPECT_THROW(propagate(s.pts, s.labels, bad), std::invalid_argument);
}

// Equal to a brute-force Algorithm 1 (double sums, all pairs) wherever the best two scores are
// not within float rounding of each other; identical for 1 and 2 threads.
TEST(Propagation, MatchesBruteForceOnRandomCloud) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 2.5f);
  const std::vector<uint16_t> pool = {0, 0, 0, 0xFFFF, 10, 40, 40, 48, 50, 50, 70, 72};
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  std::vector<Eigen::Vector3f> pts(8000);
  std::vector<uint16_t> labels(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i] = {u(rng), u(rng), u(rng) * 0.4f};
    labels[i] = pool[pick(rng)];
  }
  PropagationConfig one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const auto got = propagate(pts, labels, one);
  EXPECT_EQ(got, propagate(pts, labels, two));
  const double two_sigma2 = 2.0 * 0.1 * 0.1;
  const float r2 = 0.2f * 0.2f;
  std::size_t near_ties = 0, changed = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::map<uint16_t, double> S;
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (labels[j] == 0 || labels[j] == 0xFFFF) continue;
      const float d2 = (pts[j] - pts[i]).squaredNorm();
      if (d2 > r2) continue;
      S[labels[j]] += std::exp(-static_cast<double>(d2) / two_sigma2);
    }
    uint16_t want = labels[i];
    double best = -1, second = -1;
    for (const auto& [l, s] : S) {  // ascending labels: strict > keeps the smaller on ties
      if (s > best) {
        second = best;
        best = s;
        want = l;
      } else if (s > second) {
        second = s;
      }
    }
    if (best - second < 1e-5 * best) {
      ++near_ties;
      continue;
    }
    EXPECT_EQ(got[i], want) << "point " << i;
    changed += got[i] != labels[i];
  }
  EXPECT_LT(near_ties, pts.size() / 100);
  EXPECT_GT(changed, pts.size() / 4);  // the case is not trivial
}

// The radius-query form over a caller's index equals the grid walk bit for bit, for index cells
// larger and smaller than r, on a cloud with duplicate points and points on cell borders (equal
// distances and float sums in the same order), and for 1 and 2 threads.
TEST(Propagation, OverAnIndexEqualsTheGridWalk) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  const std::vector<uint16_t> pool = {0, 0, 0xFFFF, 10, 40, 40, 48, 50, 50, 70};
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  std::vector<Eigen::Vector3f> pts;
  std::vector<uint16_t> labels;
  for (int i = 0; i < 6000; ++i) {
    pts.emplace_back(u(rng), u(rng), 0.3f * u(rng));
    labels.push_back(pool[pick(rng)]);
    if (i % 7 == 0) {  // a duplicate with another label
      pts.push_back(pts.back());
      labels.push_back(pool[pick(rng)]);
    }
    if (i % 11 == 0) {  // a point on the 0.2 m grid's lines
      pts.emplace_back(0.2f * static_cast<float>(i % 13), 0.2f * static_cast<float>(i % 5), 0.f);
      labels.push_back(pool[pick(rng)]);
    }
  }
  // Clusters whose two labels' voters are mirror images about an unlabelled centre: the same
  // weights exactly (coordinates on a 2^-12 m lattice, so every offset is exact in float), so
  // only the order of the float sums decides between them. Some centres go each way.
  std::uniform_int_distribution<int> lattice(-400, 400);  // offsets up to ~0.1 m per axis
  std::vector<std::size_t> centres;
  for (int c = 0; c < 400; ++c) {
    const Eigen::Vector3f centre(4.f + static_cast<float>(c % 20), 4.f + static_cast<float>(c / 20),
                                 0.f);
    centres.push_back(pts.size());
    pts.push_back(centre);
    labels.push_back(0);
    for (int k = 0; k < 9; ++k) {
      const Eigen::Vector3f v(std::ldexp(static_cast<float>(lattice(rng)), -12),
                              std::ldexp(static_cast<float>(lattice(rng)), -12),
                              std::ldexp(static_cast<float>(lattice(rng)), -12));
      pts.push_back(centre + v);
      labels.push_back(40);
      pts.push_back(centre - v);
      labels.push_back(50);
    }
  }
  {
    const auto walked = propagate(pts, labels);
    std::size_t to_50 = 0;
    for (const std::size_t c : centres) to_50 += walked[c] == 50;
    EXPECT_GT(to_50, 0u);
    EXPECT_LT(to_50, centres.size());
  }
  for (const double radius : {0.2, 0.12}) {
    PropagationConfig config;
    config.radius_m = radius;
    const auto walked = propagate(pts, labels, config);
    std::size_t changed = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) changed += walked[i] != labels[i];
    EXPECT_GT(changed, pts.size() / 5) << "radius " << radius;  // not a trivial case
    for (const float cell : {0.3f, 0.1f}) {
      const MapIndex index(pts, cell);
      for (const int threads : {1, 2}) {
        config.num_threads = threads;
        EXPECT_EQ(propagate(pts, index, labels, config), walked)
            << "radius " << radius << ", cell " << cell << ", threads " << threads;
      }
    }
  }
}
