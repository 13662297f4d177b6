#include "unilips/fusion/accumulation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <stdexcept>

#include "unilips/core/labels.hpp"

namespace unilips::fusion {

void LabelCounts::add(uint16_t l) {
  if (isNoLabel(l)) return;
  if (core::isMovable(l))
    ++movable;
  else
    ++non_movable;
  for (int s = 0; s < kSlots; ++s)
    if (count[s] > 0 && label[s] == l) {
      if (count[s] < 0xFFFF) ++count[s];
      return;
    }
  int target = 0;  // an empty slot, else the smallest count (lowest slot on ties)
  for (int s = 0; s < kSlots; ++s) {
    if (count[s] == 0) {
      target = s;
      break;
    }
    if (count[s] < count[target]) target = s;
  }
  label[target] = l;
  if (count[target] < 0xFFFF) ++count[target];
}

uint16_t LabelCounts::best() const {
  uint16_t best_label = 0, best_count = 0;
  for (int s = 0; s < kSlots; ++s) {
    if (count[s] == 0) continue;
    if (count[s] > best_count || (count[s] == best_count && label[s] < best_label)) {
      best_label = label[s];
      best_count = count[s];
    }
  }
  return best_label;
}

const LabelCounts LabelAccumulator::kNoVotes{};

LabelAccumulator::LabelAccumulator(const MapIndex& index, std::size_t num_map_points,
                                   AccumulationConfig config)
    : index_(index), config_(config), counts_index_(num_map_points, kUnvoted) {
  if (num_map_points != index.size())
    throw std::invalid_argument("LabelAccumulator: num_map_points != index size");
  if (num_map_points >= kUnvoted)
    throw std::invalid_argument("LabelAccumulator: more than 2^32 - 2 map points");
}

void LabelAccumulator::add(std::size_t m, uint16_t label) {
  uint32_t& s = counts_index_[m];
  if (s == kUnvoted) {
    if (voted_ % kChunk == 0) chunks_.emplace_back().reserve(kChunk);
    chunks_.back().emplace_back();
    s = voted_++;
  }
  chunks_[s / kChunk][s % kChunk].add(label);
  ++associated_;
}

void LabelAccumulator::addScan(const std::vector<Eigen::Vector3f>& scan_sensor,
                               const Eigen::Isometry3d& T_world_scan,
                               const std::vector<uint16_t>& labels) {
  if (labels.size() != scan_sensor.size())
    throw std::invalid_argument("LabelAccumulator::addScan: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(scan_sensor.size()) + " points");
  const Eigen::Isometry3f T = T_world_scan.cast<float>();
  const auto radius = static_cast<float>(config_.max_correspondence_m);
  std::vector<int> nearest(scan_sensor.size(), -1);
  tbb::task_arena arena(config_.num_threads > 0 ? config_.num_threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, scan_sensor.size(), 2048),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t j = r.begin(); j != r.end(); ++j) {
                          if (isNoLabel(labels[j])) continue;
                          const Eigen::Vector3f q = T * scan_sensor[j];
                          nearest[j] = index_.nearest(q, radius);
                        }
                      });
  });
  for (std::size_t j = 0; j < scan_sensor.size(); ++j) {
    if (nearest[j] >= 0) add(static_cast<std::size_t>(nearest[j]), labels[j]);
  }
}

void LabelAccumulator::addScan(const std::vector<uint16_t>& labels, const ScanMatches& matches) {
  const auto radius = static_cast<float>(config_.max_correspondence_m);
  if (labels.size() != matches.match.size() || !(matches.radius_m >= radius))
    throw std::invalid_argument("LabelAccumulator::addScan: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(matches.match.size()) +
                                " matches, or matches of a smaller radius");
  for (std::size_t j = 0; j < labels.size(); ++j) {
    if (isNoLabel(labels[j])) continue;
    const int m = matches.within(j, radius);
    if (m >= 0) add(static_cast<std::size_t>(m), labels[j]);
  }
}

std::vector<uint16_t> LabelAccumulator::labels() const {
  std::vector<uint16_t> out(counts_index_.size());
  for (std::size_t i = 0; i < counts_index_.size(); ++i) out[i] = countsOf(i).best();
  return out;
}

}  // namespace unilips::fusion
