#pragma once
// Minimum-cost rectangular assignment with a gate (§3.4: the tracker's per-frame association).
#include <Eigen/Core>
#include <vector>

namespace unilips::boxes {

// For each row of cost (rows x cols, any sizes incl. 0), the matched column or -1.
// Pairs with cost > max_cost (and NaN costs) are forbidden: never matched. Among assignments
// of allowed pairs the result has the largest number of matches and, among those, the least
// total cost (a shortest-augmenting-path Hungarian / Jonker-Volgenant solve, O(n^2 m) for
// n = min(rows, cols), m = max(rows, cols)). Each column is matched at most once.
std::vector<int> solveAssignment(const Eigen::MatrixXd& cost, double max_cost);

}  // namespace unilips::boxes
