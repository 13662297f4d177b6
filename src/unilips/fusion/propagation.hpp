#pragma once
// Probabilistic label propagation, Algorithm 1 of §3.3:
//   N_i = {(p_j, l_j) : ||p_i - p_j|| <= r, l_j not in {0, -1}}   (p_i itself included)
//   S_l = sum_{N_i} w_ij * delta(l_j = l),  w_ij = exp(-||p_i - p_j||^2 / (2 sigma^2)),
//   sigma = r / 2;  l_i = argmax_l S_l if N_i is not empty, else l_i is kept.
// Our readings of what the algorithm leaves open:
//  - "-1" is 0xFFFF in our uint16 label space: labels 0 and 0xFFFF are excluded (isNoLabel).
//  - One pass, Jacobi style: every point reads the labels as given (the previous labels), never
//    those already refined in this pass, so the result does not depend on the visiting order
//    and the pass runs in parallel, deterministically (the same for any thread count).
//  - Ties of S_l (equal float sums): the smaller label id wins.
//  - Weights and sums are float; neighbours are summed in the grid's cell order.
// The points are searched on a MapIndex grid with cell = r (27 cells per point).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "unilips/fusion/map_index.hpp"

namespace unilips::fusion {

struct PropagationConfig {
  double radius_m = 0.2;  // neighbourhood radius r, m (paper: 0.2 m); sigma = r / 2
  int num_threads = 0;    // 0 = all cores (TBB default)
};

// points: e.g. the map M; labels: one per point (e.g. LabelAccumulator::labels()).
// Returns the refined labels. Throws std::invalid_argument on mismatched sizes or radius <= 0.
std::vector<uint16_t> propagate(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<uint16_t>& labels,
                                const PropagationConfig& config = {});

// The same labels, bit for bit, with the neighbours found by radius queries on `index`, a
// MapIndex (Use::queries) built over `points`: no grid of its own (16 bytes per point less at
// the peak, the caller's index being kept anyway), but slower: each cell's neighbours are sorted
// into the walk's order (on the 1000-frame drive's map, 2.8 s against 2.3 s for the walk, its
// grid built). The pipeline runs the walk, at a point of the fusion where its grid does not
// raise the peak. Cell by cell when index.cellSize() >= radius_m * (1 + 1e-4) (a 0.3 m index
// for r = 0.2 m); a radius query per point otherwise.
// Throws std::invalid_argument as above, when index.size() != points.size() or a point lies
// outside the r-cell grid's range (as the walk's own index would), and std::logic_error for a
// Use::grid_walk index.
std::vector<uint16_t> propagate(const std::vector<Eigen::Vector3f>& points, const MapIndex& index,
                                const std::vector<uint16_t>& labels,
                                const PropagationConfig& config = {});

}  // namespace unilips::fusion
