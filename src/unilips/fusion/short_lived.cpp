#include "unilips/fusion/short_lived.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>

namespace unilips::fusion {

ObservationWindow::ObservationWindow(std::size_t map_points)
    : first_(map_points, std::numeric_limits<int32_t>::max()), last_(map_points, -1) {}

void ObservationWindow::addScan(uint32_t scan, const ScanMatches& matches, float radius_m) {
  if (!(radius_m <= matches.radius_m))
    throw std::invalid_argument("ObservationWindow: radius beyond the matches' search radius");
  const auto s = static_cast<int32_t>(scan);
  // In parallel: a map point's first / last scan only move towards s. Every thread of this call
  // that moves one writes the same value, s, so a plain atomic store is the atomic min / max
  // (no compare-and-swap, whose locked instruction cost more than the rest of the loop): the
  // windows do not depend on the threads' order, nor on the scans' order.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, matches.match.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t j = r.begin(); j != r.end(); ++j) {
                        const int m = matches.within(j, radius_m);
                        if (m < 0 || static_cast<std::size_t>(m) >= first_.size()) continue;
                        std::atomic_ref<int32_t> first(first_[m]), last(last_[m]);
                        if (s < first.load(std::memory_order_relaxed))
                          first.store(s, std::memory_order_relaxed);
                        if (s > last.load(std::memory_order_relaxed))
                          last.store(s, std::memory_order_relaxed);
                      }
                    });
}

std::size_t dropShortLivedUnlabelled(const std::vector<Eigen::Vector3f>& map_points,
                                     const MapIndex& index, const std::vector<uint16_t>& labels,
                                     const std::vector<uint32_t>& observations,
                                     const ObservationWindow& window,
                                     const std::vector<double>& scan_times_s,
                                     const ShortLivedConfig& config,
                                     std::vector<uint8_t>& is_static) {
  const std::size_t n = map_points.size();
  if (labels.size() != n || observations.size() != n || window.size() != n ||
      is_static.size() != n || index.size() != n)
    throw std::invalid_argument("dropShortLivedUnlabelled: one value per map point expected");
  if (!(config.radius_m > 0.0) || !(config.max_span_s >= 0.0) || !(config.edge_margin_s >= 0.0))
    throw std::invalid_argument("dropShortLivedUnlabelled: radius must be > 0, times >= 0");
  if (config.max_observations == 0 || scan_times_s.empty()) return 0;
  for (std::size_t m = 0; m < n; ++m)
    if (window.seen(m) && static_cast<std::size_t>(window.last(m)) >= scan_times_s.size())
      throw std::invalid_argument("dropShortLivedUnlabelled: a window names an unknown scan");
  // Timestamps carry rounding and jitter: a millisecond of slack on every comparison.
  constexpr double kSlack = 1e-3;
  const double log_begin = scan_times_s.front(), log_end = scan_times_s.back();
  const auto radius = static_cast<float>(config.radius_m);

  const auto candidate = [&](std::size_t m) {
    return is_static[m] && labels[m] == 0 && observations[m] <= config.max_observations;
  };
  // The matched scans of a set of map points, and the rule's verdict on them.
  struct Span {
    int32_t lo = std::numeric_limits<int32_t>::max(), hi = -1;
    void add(const ObservationWindow& w, std::size_t k) {
      if (!w.seen(k)) return;
      lo = std::min(lo, w.first(k));
      hi = std::max(hi, w.last(k));
    }
  };
  const auto tooLongOrCut = [&](const Span& w) {  // settles "stays", for any superset too
    const double t_lo = scan_times_s[static_cast<std::size_t>(w.lo)];
    const double t_hi = scan_times_s[static_cast<std::size_t>(w.hi)];
    return t_lo - log_begin < config.edge_margin_s - kSlack ||
           log_end - t_hi < config.edge_margin_s - kSlack ||
           t_hi - t_lo > config.max_span_s + kSlack;
  };
  // A little inside the radius, so that what it finds is surely within the radius query's too.
  const float near_r2 = radius * radius * (1.f - 1e-4f);
  // A verdict on part of a neighbourhood holds for the whole only when later scans are not
  // earlier in time; a log whose timestamps go back gets the full query for every candidate.
  const bool pre_test = std::is_sorted(scan_times_s.begin(), scan_times_s.end());

  std::vector<uint8_t> drop(n, 0);  // decided from the flags as given: order does not matter
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, index.numCells(), 256), [&](const auto& r) {
    std::vector<std::pair<uint32_t, uint32_t>> near_cells;
    std::vector<int> neighbours;
    for (std::size_t cell = r.begin(); cell != r.end(); ++cell) {
      const auto [begin, end] = index.cellSlots(cell);
      bool any = false;
      for (uint32_t s = begin; s < end && !any; ++s)
        any = candidate(static_cast<std::size_t>(index.sortedToOriginal(s)));
      if (!any) continue;
      index.neighbourCells(cell, near_cells);
      for (uint32_t s = begin; s < end; ++s) {
        const auto m = static_cast<std::size_t>(index.sortedToOriginal(s));
        if (!candidate(m)) continue;
        const Eigen::Vector3f p = map_points[m];
        // The neighbours in the 27 cells around first (a subset of the neighbourhood): a window
        // already too long, or cut by the log's ends, settles most candidates without the query.
        if (pre_test) {
          Span near;
          for (const auto& [cb, ce] : near_cells)
            for (uint32_t q = cb; q < ce; ++q)
              if ((index.sortedPoint(q) - p).squaredNorm() <= near_r2)
                near.add(window, static_cast<std::size_t>(index.sortedToOriginal(q)));
          if (near.hi >= 0 && tooLongOrCut(near)) continue;
        }
        index.radius(p, radius, neighbours);
        Span all;
        for (const int k : neighbours) all.add(window, static_cast<std::size_t>(k));
        // Nothing near was matched: no evidence either way.
        if (all.hi >= 0 && !tooLongOrCut(all)) drop[m] = 1;
      }
    }
  });
  std::size_t dropped = 0;
  for (std::size_t m = 0; m < n; ++m)
    if (drop[m]) {
      is_static[m] = 0;
      ++dropped;
    }
  return dropped;
}

}  // namespace unilips::fusion
