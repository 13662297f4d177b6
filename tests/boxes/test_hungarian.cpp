// solveAssignment against a brute-force search over all partial assignments: the same number of
// matches (the most the gate allows) and the same least total cost; gated pairs never matched.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "unilips/outputs/boxes/hungarian.hpp"

using unilips::boxes::solveAssignment;

namespace {

struct Best {
  int matches = -1;
  double cost = std::numeric_limits<double>::infinity();
};

// Every row takes an unused allowed column or none; keeps (most matches, least cost).
void bruteForce(const Eigen::MatrixXd& cost, double gate, int row, std::vector<char>& used,
                int matches, double total, Best& best) {
  if (row == cost.rows()) {
    if (matches > best.matches || (matches == best.matches && total < best.cost))
      best = {matches, total};
    return;
  }
  bruteForce(cost, gate, row + 1, used, matches, total, best);
  for (int j = 0; j < cost.cols(); ++j) {
    if (used[j] || !(cost(row, j) <= gate)) continue;
    used[j] = 1;
    bruteForce(cost, gate, row + 1, used, matches + 1, total + cost(row, j), best);
    used[j] = 0;
  }
}

// Checks validity (injective, allowed) and returns (matches, cost) of an assignment.
Best evaluate(const Eigen::MatrixXd& cost, double gate, const std::vector<int>& assignment) {
  EXPECT_EQ(assignment.size(), static_cast<std::size_t>(cost.rows()));
  std::vector<char> used(cost.cols(), 0);
  Best b{0, 0.0};
  for (std::size_t i = 0; i < assignment.size(); ++i) {
    const int j = assignment[i];
    if (j < 0) continue;
    EXPECT_LT(j, cost.cols());
    EXPECT_FALSE(used[j]) << "column " << j << " matched twice";
    EXPECT_LE(cost(i, j), gate) << "gated pair matched";
    used[j] = 1;
    ++b.matches;
    b.cost += cost(i, j);
  }
  return b;
}

}  // namespace

TEST(Hungarian, MatchesBruteForceOnRandomGatedMatrices) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> size(1, 6);
  std::uniform_real_distribution<double> value(-2.0, 10.0);
  std::uniform_real_distribution<double> gate_of(0.0, 12.0);
  for (int trial = 0; trial < 400; ++trial) {
    const int rows = size(rng), cols = size(rng);
    Eigen::MatrixXd cost(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) cost(i, j) = value(rng);
    const double gate = gate_of(rng);  // from nothing to everything allowed
    Best best;
    std::vector<char> used(cols, 0);
    bruteForce(cost, gate, 0, used, 0, 0.0, best);
    const Best got = evaluate(cost, gate, solveAssignment(cost, gate));
    ASSERT_EQ(got.matches, best.matches) << "trial " << trial << "\n" << cost;
    ASSERT_NEAR(got.cost, best.cost, 1e-9) << "trial " << trial << "\n" << cost;
  }
}

TEST(Hungarian, PrefersMoreMatchesOverCheaperFewer) {
  // Row 0 alone on column 0 costs 0.1, but then row 1 (allowed only on column 0) is unmatched;
  // the gated optimum matches both.
  Eigen::MatrixXd cost(2, 2);
  cost << 0.1, 1.9, 1.9, 5.0;
  const std::vector<int> a = solveAssignment(cost, 2.0);
  EXPECT_EQ(a, (std::vector<int>{1, 0}));
}

TEST(Hungarian, GatedEntriesAreForbiddenNotDropped) {
  // The ungated optimum {0->0, 1->1} (cost 7) holds the gated pair 1->1; matching and then
  // dropping it would leave row 1 unmatched. The gated optimum matches both: {0->1, 1->0}.
  Eigen::MatrixXd cost(2, 2);
  cost << 1.0, 4.0, 4.0, 6.0;
  EXPECT_EQ(solveAssignment(cost, 5.0), (std::vector<int>{1, 0}));
}

TEST(Hungarian, EdgeCases) {
  EXPECT_TRUE(solveAssignment(Eigen::MatrixXd(0, 0), 1.0).empty());
  EXPECT_TRUE(solveAssignment(Eigen::MatrixXd(0, 4), 1.0).empty());
  EXPECT_EQ(solveAssignment(Eigen::MatrixXd(3, 0), 1.0), (std::vector<int>{-1, -1, -1}));
  Eigen::MatrixXd all_gated = Eigen::MatrixXd::Constant(2, 3, 5.0);
  EXPECT_EQ(solveAssignment(all_gated, 1.0), (std::vector<int>{-1, -1}));
  Eigen::MatrixXd with_nan(1, 2);
  with_nan << std::numeric_limits<double>::quiet_NaN(), 0.5;
  EXPECT_EQ(solveAssignment(with_nan, 1.0), (std::vector<int>{1}));
  // Tall matrix: 3 rows compete for one column; the cheapest wins.
  Eigen::MatrixXd tall(3, 1);
  tall << 0.7, 0.2, 0.9;
  EXPECT_EQ(solveAssignment(tall, 1.0), (std::vector<int>{-1, 0, -1}));
  // Large magnitudes keep their order.
  Eigen::MatrixXd big(2, 2);
  big << 1e9, 1e9 + 3, 1e9 + 1, 1e9 + 1;
  EXPECT_EQ(solveAssignment(big, 2e9), (std::vector<int>{0, 1}));
}
