#pragma once
// Semantic multimodal propagation, first half (§3.3): every labelled point of every scan is
// associated with its nearest map point, which keeps the label-count pairs {(l_ij, n_ij)} of
// the paper, plus the movable / non-movable counts that C(m) of f_IWU needs.
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "unilips/fusion/map_index.hpp"

namespace unilips::fusion {

// Label ids that carry no label: 0 (unlabelled) and 0xFFFF (the paper's "-1" in uint16).
inline bool isNoLabel(uint16_t l) {
  return l == 0 || l == 0xFFFF;
}

// The label-count pairs of one map point, 24 bytes: kSlots (label, count) slots and exact
// movable / non-movable totals (core::isMovable of each added label).
// Slots: a slot is empty while its count is 0. With at most kSlots distinct labels the counts
// are exact. A further label takes over the slot with the smallest count (ties: the lowest slot)
// and gets that count + 1 (Space-Saving, Metwally et al. 2005): a label with more than 1/kSlots
// of the votes is never lost, counts may be overestimated by the replaced count. Counts saturate
// at 65535. The result depends only on the order of add() calls, which the accumulator fixes.
struct LabelCounts {
  static constexpr int kSlots = 4;
  std::array<uint16_t, kSlots> label{};
  std::array<uint16_t, kSlots> count{};
  uint32_t movable = 0, non_movable = 0;

  // Counts one vote for l; no-label ids (isNoLabel) are ignored.
  void add(uint16_t l);
  // The label with the largest count; equal counts: the smaller label id; 0 when none.
  uint16_t best() const;
  uint32_t total() const { return movable + non_movable; }
};

struct AccumulationConfig {
  // Scan point -> map point association radius, m. The map holds one point per 0.1 m voxel
  // (voxel centroid), so a static scan point lies within sqrt(3) * 0.1 = 0.17 m of its own
  // voxel's point at worst; 0.2 m accepts those (the propagation radius r of the paper) and
  // rejects points of objects absent from the map (movers, at least a voxel away).
  double max_correspondence_m = 0.2;
  int num_threads = 0;  // nearest-neighbour search threads; 0 = all cores (TBB default)
};

class LabelAccumulator {
 public:
  // index: built over the map points; num_map_points must equal index.size()
  // (std::invalid_argument otherwise). Keeps a reference to index.
  LabelAccumulator(const MapIndex& index, std::size_t num_map_points,
                   AccumulationConfig config = {});

  // Each labelled scan point (not isNoLabel) is moved to the world by T_world_scan and counted
  // on its nearest map point within max_correspondence_m; points without one are ignored.
  // The search runs in parallel, the counting in scan-point order (deterministic).
  // Throws std::invalid_argument when labels.size() != scan_sensor.size().
  void addScan(const std::vector<Eigen::Vector3f>& scan_sensor,
               const Eigen::Isometry3d& T_world_scan, const std::vector<uint16_t>& labels);
  // The same with the scan's nearest map points found beforehand (matchScan over this index,
  // with the scan's pose and a radius of at least max_correspondence_m): the same counts, from
  // the labels and matches alone (one each per scan point). Throws std::invalid_argument on
  // mismatched sizes or a smaller radius.
  void addScan(const std::vector<uint16_t>& labels, const ScanMatches& matches);

  std::size_t size() const { return counts_index_.size(); }  // map points
  // Map point m's counts (all zero while it has no vote); m < size().
  const LabelCounts& countsOf(std::size_t m) const {
    const uint32_t s = counts_index_[m];
    return s == kUnvoted ? kNoVotes : chunks_[s / kChunk][s % kChunk];
  }
  // Per map point LabelCounts::best() (0 = never labelled).
  std::vector<uint16_t> labels() const;
  std::size_t associated() const { return associated_; }  // votes counted so far

 private:
  void add(std::size_t m, uint16_t label);

  // Only the map points that get a vote hold counts (about a third on the simulated drives:
  // the others lie outside every camera view): 4 bytes per map point for where its counts are,
  // plus 24 per voted one, instead of 24 per map point. Counts are placed in vote order
  // (deterministic), in chunks, so that growing never copies them.
  static constexpr uint32_t kUnvoted = 0xFFFFFFFFu;
  static constexpr std::size_t kChunk = std::size_t{1} << 16;
  static const LabelCounts kNoVotes;
  const MapIndex& index_;
  AccumulationConfig config_;
  std::vector<uint32_t> counts_index_;
  std::vector<std::vector<LabelCounts>> chunks_;
  uint32_t voted_ = 0;
  std::size_t associated_ = 0;
};

}  // namespace unilips::fusion
