#include "unilips/fusion/propagation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "unilips/fusion/accumulation.hpp"
#include "unilips/fusion/map_index.hpp"

namespace unilips::fusion {
namespace {

struct Score {
  uint16_t label;
  float s;
};

// argmax_l S_l of Algorithm 1 (ties: smaller label); `fallback` when N_i is empty.
uint16_t argmaxOf(const std::vector<Score>& scores, uint16_t fallback) {
  if (scores.empty()) return fallback;
  Score best = scores[0];
  for (std::size_t k = 1; k < scores.size(); ++k)
    if (scores[k].s > best.s || (scores[k].s == best.s && scores[k].label < best.label))
      best = scores[k];
  return best.label;
}

// The 9 columns (dx, dy in -1..1) of cells around a cell, each the contiguous run of cells
// with z - 1..z + 1: one slot range per column. Cells are visited in key order, so each column's
// cursor only moves forward (a merge walk over MapIndex::cellKeys(), no hashing).
class Columns {
 public:
  Columns(const MapIndex& index, std::size_t first_cell) : index_(index) {
    const auto& keys = index.cellKeys();
    for (int k = 0; k < 9; ++k) {
      lo_[k] = MapIndex::keyOffset(k / 3 - 1, k % 3 - 1, -1);
      const uint64_t target = keys[first_cell] + static_cast<uint64_t>(lo_[k]);
      cursor_[k] = static_cast<std::size_t>(std::lower_bound(keys.begin(), keys.end(), target) -
                                            keys.begin());
    }
  }
  // Slot ranges around `cell` (called with ascending cells).
  void around(std::size_t cell, std::vector<std::pair<uint32_t, uint32_t>>& out) {
    out.clear();
    const auto& keys = index_.cellKeys();
    for (int k = 0; k < 9; ++k) {
      const uint64_t lo = keys[cell] + static_cast<uint64_t>(lo_[k]), hi = lo + 2;
      std::size_t& c = cursor_[k];
      while (c < keys.size() && keys[c] < lo) ++c;
      std::size_t e = c;
      while (e < keys.size() && keys[e] <= hi) ++e;
      if (e > c) out.emplace_back(index_.cellSlots(c).first, index_.cellSlots(e - 1).second);
    }
  }

 private:
  const MapIndex& index_;
  int64_t lo_[9];
  std::size_t cursor_[9];
};

// Adds neighbour label l at squared distance d2 (within r) to the scores: S_l += w_ij.
void addVote(std::vector<Score>& scores, uint16_t l, float d2, float inv_two_sigma2) {
  const float w = std::exp(-d2 * inv_two_sigma2);  // w_ij
  std::size_t k = 0;
  while (k < scores.size() && scores[k].label != l) ++k;
  if (k == scores.size())
    scores.push_back({l, w});
  else
    scores[k].s += w;  // S_l
}

void checkInputs(const std::vector<Eigen::Vector3f>& points, const std::vector<uint16_t>& labels,
                 const PropagationConfig& config) {
  if (points.size() != labels.size())
    throw std::invalid_argument("propagate: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(points.size()) + " points");
  if (!(config.radius_m > 0.0)) throw std::invalid_argument("propagate: radius_m must be > 0");
}

// Cells a hair larger than r: every neighbour within r is in the 27 cells around a point even
// under float rounding of the cell coordinates. Both forms sum the neighbours in this grid's
// order: by cell key, then by point index.
float gridCell(float r) {
  return r * (1.f + 1e-4f);
}

// One cell of the grid: every point in it against the points of the 27 cells around it.
void propagateCell(const MapIndex& index, std::size_t cell, const std::vector<uint16_t>& slot_label,
                   float r2, float inv_two_sigma2, std::vector<uint16_t>& out,
                   const std::vector<std::pair<uint32_t, uint32_t>>& ranges,
                   std::vector<Score>& scores) {
  const auto [begin, end] = index.cellSlots(cell);
  for (uint32_t s = begin; s < end; ++s) {
    const Eigen::Vector3f p = index.sortedPoint(s);
    scores.clear();
    for (const auto& [b, e] : ranges)
      for (uint32_t t = b; t < e; ++t) {
        const uint16_t l = slot_label[t];
        if (isNoLabel(l)) continue;
        const float d2 = (index.sortedPoint(t) - p).squaredNorm();
        if (d2 <= r2) addVote(scores, l, d2, inv_two_sigma2);
      }
    const auto i = static_cast<std::size_t>(index.sortedToOriginal(s));
    out[i] = argmaxOf(scores, slot_label[s]);
  }
}

}  // namespace

std::vector<uint16_t> propagate(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<uint16_t>& labels,
                                const PropagationConfig& config) {
  checkInputs(points, labels, config);
  if (points.empty()) return {};
  const auto r = static_cast<float>(config.radius_m);
  const float sigma = 0.5f * r;
  const float r2 = r * r, inv_two_sigma2 = 1.f / (2.f * sigma * sigma);
  std::vector<uint16_t> out(points.size());
  tbb::task_arena arena(config.num_threads > 0 ? config.num_threads : tbb::task_arena::automatic);
  arena.execute([&] {
    // The walk needs no cell look-ups (Columns merge-walks the cell keys): no look-up table.
    const MapIndex index(points, gridCell(r), MapIndex::Use::grid_walk);
    std::vector<uint16_t> slot_label(points.size());
    for (std::size_t s = 0; s < points.size(); ++s)
      slot_label[s] = labels[static_cast<std::size_t>(index.sortedToOriginal(s))];
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, index.numCells(), 256),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        std::vector<std::pair<uint32_t, uint32_t>> ranges;
                        std::vector<Score> scores;
                        ranges.reserve(9);
                        Columns columns(index, range.begin());
                        for (std::size_t c = range.begin(); c != range.end(); ++c) {
                          columns.around(c, ranges);
                          propagateCell(index, c, slot_label, r2, inv_two_sigma2, out, ranges,
                                        scores);
                        }
                      });
  });
  return out;
}

std::vector<uint16_t> propagate(const std::vector<Eigen::Vector3f>& points, const MapIndex& index,
                                const std::vector<uint16_t>& labels,
                                const PropagationConfig& config) {
  checkInputs(points, labels, config);
  if (index.size() != points.size())
    throw std::invalid_argument("propagate: an index of " + std::to_string(index.size()) +
                                " points for " + std::to_string(points.size()) + " points");
  if (points.empty()) return {};
  const auto r = static_cast<float>(config.radius_m);
  const float sigma = 0.5f * r;
  const float r2 = r * r, inv_two_sigma2 = 1.f / (2.f * sigma * sigma);
  const float cell_m = gridCell(r);
  // Cells of at least r: every neighbour within r of a point lies in the 27 cells around its
  // cell. Smaller cells: each point is a radius query of its own.
  const bool by_cell = index.cellSize() >= cell_m;
  std::vector<uint16_t> out(points.size());
  struct Voter {
    uint64_t key;  // its cell in the grid of gridCell(r): the walk's summation order
    int index;
    uint16_t label;
    Eigen::Vector3f p;
    bool operator<(const Voter& o) const {
      return key < o.key || (key == o.key && index < o.index);
    }
  };
  const auto vote = [&](const Eigen::Vector3f& p, const std::vector<Voter>& voters,
                        std::vector<Score>& scores) {
    scores.clear();
    for (const Voter& v : voters) {
      const float d2 = (v.p - p).squaredNorm();
      if (d2 <= r2) addVote(scores, v.label, d2, inv_two_sigma2);
    }
  };
  const auto voterOf = [&](int j) {
    const auto s = static_cast<std::size_t>(j);
    return Voter{MapIndex::cellKeyOf(points[s], cell_m), j, labels[s], points[s]};
  };
  tbb::task_arena arena(config.num_threads > 0 ? config.num_threads : tbb::task_arena::automatic);
  arena.execute([&] {
    if (!by_cell) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          std::vector<int> near;
                          std::vector<Voter> voters;
                          std::vector<Score> scores;
                          for (std::size_t i = range.begin(); i != range.end(); ++i) {
                            index.radius(points[i], r, near);
                            voters.clear();
                            for (const int j : near)
                              if (!isNoLabel(labels[static_cast<std::size_t>(j)]))
                                voters.push_back(voterOf(j));
                            std::sort(voters.begin(), voters.end());
                            vote(points[i], voters, scores);
                            out[i] = argmaxOf(scores, labels[i]);
                          }
                        });
      return;
    }
    // Cell by cell: the labelled points of the 27 cells around, in the walk's order, serve
    // every point of the cell.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, index.numCells(), 64),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        std::vector<std::pair<uint32_t, uint32_t>> cells;
                        std::vector<Voter> voters;
                        std::vector<Score> scores;
                        for (std::size_t c = range.begin(); c != range.end(); ++c) {
                          index.neighbourCells(c, cells);
                          voters.clear();
                          for (const auto& [b, e] : cells)
                            for (uint32_t t = b; t < e; ++t) {
                              const int j = index.sortedToOriginal(t);
                              if (!isNoLabel(labels[static_cast<std::size_t>(j)]))
                                voters.push_back(voterOf(j));
                            }
                          std::sort(voters.begin(), voters.end());
                          const auto [begin, end] = index.cellSlots(c);
                          for (uint32_t s = begin; s < end; ++s) {
                            const auto i = static_cast<std::size_t>(index.sortedToOriginal(s));
                            vote(points[i], voters, scores);
                            out[i] = argmaxOf(scores, labels[i]);
                          }
                        }
                      });
  });
  return out;
}

}  // namespace unilips::fusion
