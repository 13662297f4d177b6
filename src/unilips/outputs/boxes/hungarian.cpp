#include "unilips/outputs/boxes/hungarian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace unilips::boxes {
namespace {

bool isAllowed(double c, double max_cost) {
  return !std::isnan(c) && c <= max_cost;
}

// Shortest augmenting paths with row/column potentials (the dense Jonker-Volgenant /
// Hungarian recurrence) for a full cost matrix with rows <= cols. Returns the column of each
// row; every row is matched.
std::vector<int> assignRowsToColumns(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based columns; column 0 is the virtual start of each augmenting path.
  std::vector<double> u(n + 1, 0), v(m + 1, 0), min_slack(m + 1);
  std::vector<int> row_of_col(m + 1, 0), previous_col(m + 1, 0);
  std::vector<char> visited(m + 1);
  for (int i = 1; i <= n; ++i) {
    row_of_col[0] = i;
    int col = 0;
    std::fill(min_slack.begin(), min_slack.end(), kInf);
    std::fill(visited.begin(), visited.end(), 0);
    do {
      visited[col] = 1;
      const int row = row_of_col[col];
      double delta = kInf;
      int next_col = 0;
      for (int j = 1; j <= m; ++j) {
        if (visited[j]) continue;
        const double slack = a(row - 1, j - 1) - u[row] - v[j];
        if (slack < min_slack[j]) {
          min_slack[j] = slack;
          previous_col[j] = col;
        }
        if (min_slack[j] < delta) {
          delta = min_slack[j];
          next_col = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (visited[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          min_slack[j] -= delta;
        }
      }
      col = next_col;
    } while (row_of_col[col] != 0);
    do {  // flip the augmenting path
      const int prev = previous_col[col];
      row_of_col[col] = row_of_col[prev];
      col = prev;
    } while (col != 0);
  }
  std::vector<int> col_of_row(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of_col[j] != 0) col_of_row[row_of_col[j] - 1] = j - 1;
  return col_of_row;
}

}  // namespace

std::vector<int> solveAssignment(const Eigen::MatrixXd& cost, double max_cost) {
  const Eigen::Index rows = cost.rows(), cols = cost.cols();
  std::vector<int> result(static_cast<std::size_t>(rows), -1);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      if (isAllowed(cost(i, j), max_cost)) {
        lo = std::min(lo, cost(i, j));
        hi = std::max(hi, cost(i, j));
      }
  if (lo > hi) return result;  // nothing allowed (or an empty matrix)

  // Forbidden pairs cost more than any difference of allowed totals, so the full assignment
  // first minimises the number of forbidden pairs (= maximises allowed matches), then the
  // allowed cost; the forbidden pairs it still contains are then left unmatched.
  const double n_pairs = static_cast<double>(std::min(rows, cols));
  const double forbidden = hi + (n_pairs + 1) * (hi - lo) + std::max(1.0, std::abs(hi));
  const bool transpose = rows > cols;
  Eigen::MatrixXd full(transpose ? cols : rows, transpose ? rows : cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) {
      const double c = isAllowed(cost(i, j), max_cost) ? cost(i, j) : forbidden;
      if (transpose)
        full(j, i) = c;
      else
        full(i, j) = c;
    }
  const std::vector<int> matched = assignRowsToColumns(full);
  for (std::size_t k = 0; k < matched.size(); ++k) {
    const int row = transpose ? matched[k] : static_cast<int>(k);
    const int col = transpose ? static_cast<int>(k) : matched[k];
    if (row < 0 || col < 0 || !isAllowed(cost(row, col), max_cost)) continue;
    result[static_cast<std::size_t>(row)] = col;
  }
  return result;
}

}  // namespace unilips::boxes
