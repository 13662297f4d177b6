#include "unilips/fusion/short_lived.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace unilips::fusion {

ObservationWindow::ObservationWindow(std::size_t map_points)
    : first_(map_points, std::numeric_limits<int32_t>::max()), last_(map_points, -1) {}

void ObservationWindow::addScan(uint32_t scan, const ScanMatches& matches, float radius_m) {
  if (!(radius_m <= matches.radius_m))
    throw std::invalid_argument("ObservationWindow: radius beyond the matches' search radius");
  const auto s = static_cast<int32_t>(scan);
  for (std::size_t j = 0; j < matches.match.size(); ++j) {
    const int m = matches.within(j, radius_m);
    if (m < 0 || static_cast<std::size_t>(m) >= first_.size()) continue;
    first_[m] = std::min(first_[m], s);
    last_[m] = std::max(last_[m], s);
  }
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

  std::vector<uint8_t> drop(n, 0);  // decided from the flags as given: order does not matter
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& range) {
    std::vector<int> neighbours;
    for (std::size_t m = range.begin(); m != range.end(); ++m) {
      if (!is_static[m] || labels[m] != 0 || observations[m] > config.max_observations) continue;
      index.radius(map_points[m], radius, neighbours);
      int32_t lo = std::numeric_limits<int32_t>::max(), hi = -1;
      for (const int k : neighbours) {
        if (!window.seen(static_cast<std::size_t>(k))) continue;
        lo = std::min(lo, window.first(static_cast<std::size_t>(k)));
        hi = std::max(hi, window.last(static_cast<std::size_t>(k)));
      }
      if (hi < 0) continue;  // nothing near was matched: no evidence either way
      const double t_lo = scan_times_s[static_cast<std::size_t>(lo)];
      const double t_hi = scan_times_s[static_cast<std::size_t>(hi)];
      const bool censored = t_lo - log_begin < config.edge_margin_s - kSlack ||
                            log_end - t_hi < config.edge_margin_s - kSlack;
      if (!censored && t_hi - t_lo <= config.max_span_s + kSlack) drop[m] = 1;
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
