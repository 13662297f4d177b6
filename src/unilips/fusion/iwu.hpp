#pragma once
// Map refinement with the Iterative Weighted Update f_IWU of §3.3. For each point p_j of scan
// s_t (sensor frame, r_j = ||p_j||) and its nearest map point m~ (after T_world_scan):
//   r*_j = min(1, r_max / r_j),   C(m~) = max(n_movable, n_non_movable) / (n_movable +
//   n_non_movable)
//   ||m~ - p_j|| <= 0.30 m:  P_t(m~) = alpha P_{t-1}(m~) + (1 - alpha) r*_j (1 + C(m~))
//   otherwise:               P_t(m~) = alpha P_{t-1}(m~) + (1 - alpha) (1 - r*_j) (1 - C(m~))
// and a map point is static when P >= tau_s. Map points no scan point selects keep their P.
// (P is a score, not a probability: its fixed point under repeated observation is 1 + C.)
//
// What the paper leaves open, and our choices (each is a field of IwuConfig):
//  - initial P: tau_s (0.5): a map point stays unless the scans speak against it. With 0 (a
//    point must be observed to be kept: once, P = 0.3 (1 + C), static only if C > 2/3) a third
//    of M left the map on the simulated drive -- points no scan point ever picks as its nearest
//    (M is finer than a scan) and points seen once outside the camera view -- SA 96.4 %, final
//    MOS IoU 40.6 %; with tau_s: SA 99.9 %, MOS 67.4 % (40 frames, 0.3 m moving radius).
//  - C of a never-labelled map point (0/0 in the formula): 0.5, the value of maximal ambiguity
//    (equal movable and non-movable votes) and the smallest C a labelled point can have, so an
//    unlabelled point is never more credible than a labelled one.
//  - one update per map point per scan (default) or one per scan point: the paper speaks of the
//    "frequency of its observations"; per scan point, a map point near the sensor is the nearest
//    of several scan points of the same sweep and gets several updates from one observation (a
//    ghost seen by a single scan then becomes static; test IwuGhost.PerScanPointKeepsDenseGhost).
//    Per map point and scan the update uses one representative scan point: the in-branch
//    (within correspondence_m) wins over the else-branch, then the smallest distance, then the
//    smaller scan index; that scan point's r* is used.
//  - the else-branch search: the nearest map point within else_search_m (1 m), not at any
//    distance: a scan point far from every map point says nothing about a particular map point.
//    +infinity gives the literal reading (the nearest at any distance).
//  - free-space evidence (optional, off by default = the paper's rule): map points that a scan saw
//    through (its spherical range image returns clearly beyond them along their ray) and that this
//    scan did not otherwise update get P <- alpha P (the else-branch with r* (1 + C) replaced by
//    0).
// Scan points are searched in parallel; updates are applied in scan-point order (deterministic).
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "unilips/fusion/accumulation.hpp"
#include "unilips/fusion/map_index.hpp"
#include "unilips/fusion/ray_image.hpp"
#include "unilips/fusion/spherical_image.hpp"

namespace unilips::fusion {

struct FreeSpaceEvidenceConfig {
  SphericalImageConfig image;  // the scan's range image (0.4 deg pixels, 3x3 min filter)
  // A map point at range d is seen through when the image range exceeds
  // d + margin_m + margin_per_m * d (beyond the 0.30 m correspondence, plus range noise).
  float margin_m = 0.3f;
  float margin_per_m = 0.01f;
  float min_range_m = 1.0f;   // map points nearer than this to the sensor are not tested, m
  float max_range_m = 80.0f;  // nor farther (sparse rays, grazing ground), m
  // ours: test along the scan's own rays (ray_image.hpp) instead of the min-filtered image.
  bool along_rays = false;
  RayImageConfig rays;
};

struct IwuConfig {
  double alpha = 0.7;              // memory of the update (paper)
  double tau_s = 0.5;              // static when P >= tau_s (paper)
  double r_max_m = 200.0;          // full-credibility radius of r* (paper), m
  double correspondence_m = 0.30;  // in-branch radius (paper), m
  double initial_p = 0.5;          // ours: tau_s, kept unless the scans speak against it
  double c_unlabelled = 0.5;       // ours: C of a map point without movable/non-movable votes
  bool one_update_per_map_point_per_scan = true;  // ours: false = one update per scan point
  // ours: the else-branch takes the nearest map point within this distance, m (>=
  // correspondence_m; +infinity = at any distance).
  double else_search_m = 1.0;
  bool free_space_evidence = false;  // ours, off = the paper's rule
  FreeSpaceEvidenceConfig free_space;
  int num_threads = 0;  // 0 = all cores (TBB default)
};

class StaticProbability {
 public:
  // index: built over map_points; counts: per map point (e.g. LabelAccumulator::counts()).
  // Keeps references to map_points and index. Throws std::invalid_argument on mismatched sizes.
  StaticProbability(const std::vector<Eigen::Vector3f>& map_points, const MapIndex& index,
                    const std::vector<LabelCounts>& counts, IwuConfig config = {});
  // The same from the confidences (iwuConfidences(counts, config)), so that a caller can free
  // the counts before the state (12 bytes per map point) is allocated.
  StaticProbability(const std::vector<Eigen::Vector3f>& map_points, const MapIndex& index,
                    std::vector<float> confidences, IwuConfig config = {});

  // One f_IWU step with scan s_t: sensor-frame (deskewed) points and T_world_scan.
  void addScan(const std::vector<Eigen::Vector3f>& scan_sensor,
               const Eigen::Isometry3d& T_world_scan);
  // The same with the scan's nearest map points found beforehand (matchScan over this index
  // with the scan's pose and a radius of at least searchRadius(config)): the same update.
  // Throws std::invalid_argument on mismatched sizes or a smaller radius.
  void addScan(const std::vector<Eigen::Vector3f>& scan_sensor,
               const Eigen::Isometry3d& T_world_scan, const ScanMatches& matches);
  // The nearest-map-point search radius of an update: max(else_search_m, correspondence_m), m.
  static float searchRadius(const IwuConfig& config);

  const std::vector<float>& probability() const { return p_; }
  std::vector<uint8_t> isStatic() const;                       // P >= tau_s (1) per map point
  const std::vector<float>& confidence() const { return c_; }  // C(m) per map point
  // Per scan statistics of the last addScan: updates of each kind.
  struct Stats {
    std::size_t in = 0, out = 0, seen_through = 0;
  };
  const Stats& lastScan() const { return stats_; }

 private:
  void update(std::size_t i, bool in, double r_star);

  const std::vector<Eigen::Vector3f>& map_;
  const MapIndex& index_;
  IwuConfig config_;
  std::vector<float> p_, c_;
  // Per map point: its representative scan point in the scan being added (iwu.cpp), all ones =
  // none.
  std::vector<uint32_t> rep_;
  Stats stats_;
};

// C(m) of §3.3 from the movable / non-movable counts; `unlabelled` when both are 0.
double confidenceOf(const LabelCounts& counts, double unlabelled);
// confidenceOf(counts[i], config.c_unlabelled) of every map point, as f_IWU keeps it (float).
std::vector<float> iwuConfidences(const std::vector<LabelCounts>& counts, const IwuConfig& config);
// The same from an accumulator (LabelAccumulator::countsOf of every map point).
std::vector<float> iwuConfidences(const LabelAccumulator& counts, const IwuConfig& config);

}  // namespace unilips::fusion

namespace unilips::fusion {

// Ours, after f_IWU: a map point labelled with a movable class (core::isMovable) that at most
// max_observations scans observed leaves M_refined (is_static[m] = 0). A mover f_mos missed
// leaves such points where it passed -- seen by the few scans it was there for, and by no later
// one if it was then hidden (pedestrians behind parked cars) -- while a parked car is seen by
// every scan that passes it. 0 = off. Returns the number of points dropped. Throws
// std::invalid_argument on mismatched sizes.
std::size_t dropShortLivedMovable(const std::vector<uint16_t>& labels,
                                  const std::vector<uint32_t>& observations,
                                  std::size_t max_observations, std::vector<uint8_t>& is_static);

}  // namespace unilips::fusion
