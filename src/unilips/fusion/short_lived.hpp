#pragma once
// Ours, after f_IWU: the trail a moving object leaves in M where neither the IWU nor the
// movable-label rule (dropShortLivedMovable) removes it. A mover f_mos missed outside every
// camera view leaves map points that no image labelled, each hit by the one scan that saw the
// mover there; the IWU keeps them (one hit, P >= tau_s) unless a later scan point lands near,
// and their label is 0, not movable. What sets them apart is time: a mover occupies a place for
// a fraction of a second (a car of 4.5 m at 10 m/s: 0.45 s), while a static surface stays in
// the sensor's view for seconds, hit by scan after scan -- each 0.1 m voxel of a far wall
// perhaps once, but its neighbourhood by many scans over a long time.
//
// The rule: an unlabelled map point seen by at most max_observations scans leaves M_refined
// when every scan point that matched a map point within radius_m of it (within the IWU's
// correspondence radius) came from scans spanning at most max_span_s. Near the ends of the log
// that window is cut short by the recording, not by the scene: a neighbourhood first matched
// within edge_margin_s of the first scan, or last within edge_margin_s of the last, is not
// judged. 100-frame urban drive: DA 93.30 -> 95.06, SA 99.79 -> 99.65, MOS IoU 88.90 -> 87.74.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "unilips/fusion/map_index.hpp"

namespace unilips::fusion {

struct ShortLivedConfig {
  uint32_t max_observations =
      1;                       // candidates: unlabelled, seen by at most this many scans; 0 = off
  double radius_m = 0.5;       // the neighbourhood in M, m
  double max_span_s = 1.0;     // observed only within this window: a trail, s
  double edge_margin_s = 1.0;  // windows this near the log's first / last scan: not judged, s
};

// Per map point, the first and the last scan one of whose points matched it (its nearest map
// point within radius_m), filled scan by scan in any order.
class ObservationWindow {
 public:
  explicit ObservationWindow(std::size_t map_points);
  // matches: scan `scan`'s nearest map points (matchScan with a radius >= radius_m). Throws
  // std::invalid_argument when radius_m exceeds the matches' search radius.
  void addScan(uint32_t scan, const ScanMatches& matches, float radius_m);
  bool seen(std::size_t m) const { return last_[m] >= 0; }
  int32_t first(std::size_t m) const { return first_[m]; }  // valid when seen(m)
  int32_t last(std::size_t m) const { return last_[m]; }
  std::size_t size() const { return first_.size(); }

 private:
  std::vector<int32_t> first_, last_;  // last -1: never matched
};

// The rule above over M: index built over map_points; labels (0 = unlabelled), observations
// (scans per point, the static map's count) and window: one per map point; scan_times_s: one
// per scan (the window's scan indices). Points judged short-lived get is_static[m] = 0 (points
// already 0 are not candidates but still count as neighbours). Deterministic; parallel over
// points. Returns the number of points dropped. Throws std::invalid_argument on mismatched
// sizes, a radius <= 0 or a negative time.
std::size_t dropShortLivedUnlabelled(const std::vector<Eigen::Vector3f>& map_points,
                                     const MapIndex& index, const std::vector<uint16_t>& labels,
                                     const std::vector<uint32_t>& observations,
                                     const ObservationWindow& window,
                                     const std::vector<double>& scan_times_s,
                                     const ShortLivedConfig& config,
                                     std::vector<uint8_t>& is_static);

}  // namespace unilips::fusion
