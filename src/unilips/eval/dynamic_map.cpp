#include "unilips/eval/dynamic_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "unilips/core/map_index.hpp"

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

struct DynamicMapScorer::Impl {
  core::MapIndex index;
  float max_dist_m;
};

DynamicMapScorer::DynamicMapScorer(const std::vector<Eigen::Vector3f>& output_map,
                                   double min_dis_m) {
  if (!(min_dis_m >= 0.0))
    throw std::invalid_argument("evaluateDynamicMap: min_dis_m must be >= 0");
  // A grid of 0.3 m cells (or min_dis_m when larger): a query within min_dis_m then reads the
  // points of a few cells only. The search is exact; an empty map keeps nothing.
  const float min_dis = static_cast<float>(min_dis_m);
  impl_ =
      std::make_unique<Impl>(Impl{core::MapIndex(output_map, std::max(0.3f, min_dis)), min_dis});
}

DynamicMapScorer::~DynamicMapScorer() = default;

void DynamicMapScorer::add(const std::vector<Eigen::Vector3f>& gt_points,
                           const std::vector<uint8_t>& gt_dynamic, MapScores& s) const {
  if (gt_points.size() != gt_dynamic.size())
    throw std::invalid_argument("evaluateDynamicMap: " + std::to_string(gt_points.size()) +
                                " GT points for " + std::to_string(gt_dynamic.size()) +
                                " dynamic flags");
  const core::MapIndex& index = impl_->index;
  MapScores part;
  for (size_t i = 0; i < gt_points.size(); ++i) {
    // Any point within min_dis_m will do: the count stops at the first (p's own cell first),
    // where nearest() goes on looking for the closest (117-130 against 175-182 ns a query on
    // the 1000-frame drive's static map).
    const bool kept = index.countWithin(gt_points[i], impl_->max_dist_m, 1) > 0;
    if (gt_dynamic[i] != 0) {
      ++part.dynamic_total;
      if (!kept) ++part.dynamic_removed;
    } else {
      ++part.static_total;
      if (kept) ++part.static_kept;
    }
  }
  merge(part, s);
}

void DynamicMapScorer::merge(const MapScores& part, MapScores& s) {
  s.static_total += part.static_total;
  s.static_kept += part.static_kept;
  s.dynamic_total += part.dynamic_total;
  s.dynamic_removed += part.dynamic_removed;
  s.sa_pct = ratioPct(s.static_kept, s.static_total);
  s.da_pct = ratioPct(s.dynamic_removed, s.dynamic_total);
  s.aa_pct = associatedAccuracyPct(s.sa_pct, s.da_pct);
  s.ha_pct = harmonicAccuracyPct(s.sa_pct, s.da_pct);
}

MapScores evaluateDynamicMap(const std::vector<Eigen::Vector3f>& gt_points,
                             const std::vector<uint8_t>& gt_dynamic,
                             const std::vector<Eigen::Vector3f>& output_map, double min_dis_m) {
  if (gt_points.size() != gt_dynamic.size())
    throw std::invalid_argument("evaluateDynamicMap: " + std::to_string(gt_points.size()) +
                                " GT points for " + std::to_string(gt_dynamic.size()) +
                                " dynamic flags");
  MapScores s;
  DynamicMapScorer(output_map, min_dis_m).add(gt_points, gt_dynamic, s);
  return s;
}

}  // namespace unilips::eval
