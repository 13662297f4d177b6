#pragma once
// Internal to the depth metrics (depth.cpp): points counted by range bin.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace unilips::eval::detail {

// Adds to counts[k] the points whose range (p.cast<double>().norm(), m) lies in
// [edges[k], edges[k + 1]); edges increase strictly, counts has edges.size() - 1 entries.
void countRanges(const std::vector<Eigen::Vector3f>& points, const std::vector<double>& edges,
                 std::vector<std::size_t>& counts);

}  // namespace unilips::eval::detail
