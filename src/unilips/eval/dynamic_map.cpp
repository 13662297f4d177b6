#include "unilips/eval/dynamic_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "unilips/core/kdtree.hpp"

namespace unilips::eval {
namespace {

// part / total in %, with the empty-class rule (100 % when total == 0).
double ratioPct(int64_t part, int64_t total) {
  return total > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(total) : 100.0;
}

}  // namespace

double associatedAccuracyPct(double sa_pct, double da_pct) {
  return std::sqrt(sa_pct * da_pct);
}

double harmonicAccuracyPct(double sa_pct, double da_pct) {
  const double sum = sa_pct + da_pct;
  return sum > 0.0 ? 2.0 * sa_pct * da_pct / sum : 0.0;
}

MapScores evaluateDynamicMap(const std::vector<Eigen::Vector3f>& gt_points,
                             const std::vector<uint8_t>& gt_dynamic,
                             const std::vector<Eigen::Vector3f>& output_map, double min_dis_m) {
  if (gt_points.size() != gt_dynamic.size())
    throw std::invalid_argument("evaluateDynamicMap: " + std::to_string(gt_points.size()) +
                                " GT points for " + std::to_string(gt_dynamic.size()) +
                                " dynamic flags");
  if (!(min_dis_m >= 0.0))
    throw std::invalid_argument("evaluateDynamicMap: min_dis_m must be >= 0");

  MapScores s;
  const core::KdTree tree(output_map);  // empty map: nearest() reports index == size()
  const double max_sq = min_dis_m * min_dis_m;
  for (size_t i = 0; i < gt_points.size(); ++i) {
    const core::Neighbor nb = tree.nearest(gt_points[i]);
    const bool kept = nb.index < tree.size() && static_cast<double>(nb.distance_sq) <= max_sq;
    if (gt_dynamic[i] != 0) {
      ++s.dynamic_total;
      if (!kept) ++s.dynamic_removed;
    } else {
      ++s.static_total;
      if (kept) ++s.static_kept;
    }
  }
  s.sa_pct = ratioPct(s.static_kept, s.static_total);
  s.da_pct = ratioPct(s.dynamic_removed, s.dynamic_total);
  s.aa_pct = associatedAccuracyPct(s.sa_pct, s.da_pct);
  s.ha_pct = harmonicAccuracyPct(s.sa_pct, s.da_pct);
  return s;
}

}  // namespace unilips::eval
