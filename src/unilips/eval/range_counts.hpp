#pragma once
// Internal to the depth metrics (depth.cpp): the range bins, and points counted by them.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace unilips::eval::detail {

// Bin of value v in [e_k, e_k+1), or -1 outside [e_0, e_last) (NaN included): the number of
// edges <= v, less one (the edges increase strictly), counted without branches -- values come
// in random order (ranges of dense points, depths of pixels).
inline int binOf(const std::vector<double>& edges, double v) {
  if (!(v >= edges.front() && v < edges.back())) return -1;
  int at_or_below = 0;
  for (const double e : edges) at_or_below += e <= v ? 1 : 0;
  return at_or_below - 1;
}

// Adds to counts[k] the points whose range (p.cast<double>().norm(), m) lies in
// [edges[k], edges[k + 1]); edges increase strictly, counts has edges.size() - 1 entries.
void countRanges(const std::vector<Eigen::Vector3f>& points, const std::vector<double>& edges,
                 std::vector<std::size_t>& counts);

// bin[i] = binOf(edges, v[i]) for the depths v[i] > 0 that are finite, -1 for the others; a
// loop without branches (for the depth metrics' pass over every ground-truth pixel).
void depthBins(const float* v, std::size_t n, const std::vector<double>& edges, int32_t* bin);

}  // namespace unilips::eval::detail
