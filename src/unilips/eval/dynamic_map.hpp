#pragma once
// DynamicMap benchmark scores (../shared/METRICS.md, "Dynamic points in a map"): every
// ground-truth map point is labelled static or dynamic; it counts as kept when the output map
// holds a point within min_dis of it, otherwise as removed.
//   SA = kept GT-static / all GT-static, DA = removed GT-dynamic / all GT-dynamic,
//   AA = sqrt(SA * DA), HA = 2 * SA * DA / (SA + DA) (0 when SA + DA = 0); all in %.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace unilips::eval {

struct MapScores {
  double sa_pct = 0.0;          // static accuracy, %
  double da_pct = 0.0;          // dynamic accuracy, %
  double aa_pct = 0.0;          // associated accuracy sqrt(SA * DA), %
  double ha_pct = 0.0;          // harmonic mean 2 SA DA / (SA + DA), %; 0 when SA + DA = 0
  int64_t static_total = 0;     // GT points labelled static
  int64_t static_kept = 0;      // ... of which the output map kept
  int64_t dynamic_total = 0;    // GT points labelled dynamic
  int64_t dynamic_removed = 0;  // ... of which the output map removed
};

// Scores one output map against the labelled ground-truth map. gt_dynamic[i] != 0 marks
// gt_points[i] dynamic. A GT point is kept when its nearest output-map point lies at a distance
// <= min_dis_m (inclusive; 0.05 m in the benchmark). Empty-class rule: a class with no GT points
// scores 100 % (nothing to keep or remove was mishandled), so e.g. a map without dynamic points
// is judged by SA alone in AA/HA; the *_total counts tell the case apart. An empty output map
// keeps nothing. Throws std::invalid_argument when gt_points and gt_dynamic differ in size or
// min_dis_m < 0.
MapScores evaluateDynamicMap(const std::vector<Eigen::Vector3f>& gt_points,
                             const std::vector<uint8_t>& gt_dynamic,
                             const std::vector<Eigen::Vector3f>& output_map,
                             double min_dis_m = 0.05);

// The same scores with the ground truth given a part at a time (e.g. scan by scan, so the
// ground-truth map of a long log is never held whole): one search structure over the output map,
// any number of score sets counted against it.
class DynamicMapScorer {
 public:
  // Throws std::invalid_argument when min_dis_m < 0, or when an output-map point is not finite or
  // lies farther than about 314 km from the origin (the limit of core::MapIndex's 0.3 m grid).
  DynamicMapScorer(const std::vector<Eigen::Vector3f>& output_map, double min_dis_m = 0.05);
  ~DynamicMapScorer();
  // Counts gt_points (gt_dynamic[i] != 0: dynamic) into `scores` and brings its percentages up to
  // date. Safe from several threads at once (with different `scores`). Throws
  // std::invalid_argument when the sizes differ.
  void add(const std::vector<Eigen::Vector3f>& gt_points, const std::vector<uint8_t>& gt_dynamic,
           MapScores& scores) const;
  // The counts of `part` added to `total`, percentages brought up to date.
  static void merge(const MapScores& part, MapScores& total);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The combined scores from SA and DA in % (AA, HA as above); exposed so published (SA, DA)
// pairs can be checked against their AA.
double associatedAccuracyPct(double sa_pct, double da_pct);
double harmonicAccuracyPct(double sa_pct, double da_pct);

}  // namespace unilips::eval
