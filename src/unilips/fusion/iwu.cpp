#include "unilips/fusion/iwu.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "unilips/core/labels.hpp"

namespace unilips::fusion {
namespace {

// r*_j = min(1, r_max / r_j), r_j = ||p_j|| in the sensor frame (r_j = 0: 1).
double rStar(const Eigen::Vector3f& p_sensor, double r_max) {
  const double r = p_sensor.cast<double>().norm();
  return r > r_max ? r_max / r : 1.0;
}

constexpr uint32_t kNoRepresentative = ~uint32_t{0};

// Representative order per map point and scan -- in-branch first, then the nearer scan point,
// then the smaller scan index -- as one integer: bit 63 out-of-branch, bits 62..32 the squared
// distance's bits (a non-negative float's bits order as its value and fit in 31 bits), bits
// 31..0 the scan index.
uint64_t representativeKey(bool in, float d2, std::size_t j) {
  return (uint64_t{!in} << 63) | (uint64_t{std::bit_cast<uint32_t>(d2)} << 32) |
         static_cast<uint32_t>(j);
}

}  // namespace

double confidenceOf(const LabelCounts& counts, double unlabelled) {
  const double sum = static_cast<double>(counts.movable) + counts.non_movable;
  if (sum == 0.0) return unlabelled;
  return std::max(counts.movable, counts.non_movable) / sum;
}

namespace {

// confidenceOf(countsOf(i)) for i < n, as f_IWU keeps it (float).
template <class CountsOf>
std::vector<float> confidencesOf(std::size_t n, const CountsOf& countsOf, const IwuConfig& config) {
  std::vector<float> c(n);
  for (std::size_t i = 0; i < n; ++i)
    c[i] = static_cast<float>(confidenceOf(countsOf(i), config.c_unlabelled));
  return c;
}

}  // namespace

std::vector<float> iwuConfidences(const std::vector<LabelCounts>& counts, const IwuConfig& config) {
  return confidencesOf(
      counts.size(), [&](std::size_t i) -> const LabelCounts& { return counts[i]; }, config);
}

std::vector<float> iwuConfidences(const LabelAccumulator& counts, const IwuConfig& config) {
  return confidencesOf(
      counts.size(), [&](std::size_t i) -> const LabelCounts& { return counts.countsOf(i); },
      config);
}

StaticProbability::StaticProbability(const std::vector<Eigen::Vector3f>& map_points,
                                     const MapIndex& index, const std::vector<LabelCounts>& counts,
                                     IwuConfig config)
    : StaticProbability(map_points, index, iwuConfidences(counts, config), config) {}

StaticProbability::StaticProbability(const std::vector<Eigen::Vector3f>& map_points,
                                     const MapIndex& index, std::vector<float> confidences,
                                     IwuConfig config)
    : map_(map_points), index_(index), config_(config), c_(std::move(confidences)) {
  if (index.size() != map_points.size() || c_.size() != map_points.size())
    throw std::invalid_argument("StaticProbability: map points, index and counts differ in size");
  p_.assign(map_points.size(), static_cast<float>(config.initial_p));
  rep_.assign(map_points.size(), kNoRepresentative);
}

void StaticProbability::update(std::size_t i, bool in, double r_star) {
  const double a = config_.alpha, c = c_[i];
  const double target = in ? r_star * (1.0 + c) : (1.0 - r_star) * (1.0 - c);
  p_[i] = static_cast<float>(a * p_[i] + (1.0 - a) * target);
}

float StaticProbability::searchRadius(const IwuConfig& config) {
  return static_cast<float>(std::max(config.else_search_m, config.correspondence_m));
}

void StaticProbability::addScan(const std::vector<Eigen::Vector3f>& scan,
                                const Eigen::Isometry3d& T_world_scan) {
  ScanMatches matches;
  tbb::task_arena arena(config_.num_threads > 0 ? config_.num_threads : tbb::task_arena::automatic);
  arena.execute([&] {
    matches = matchScan(index_, scan, T_world_scan.cast<float>(), searchRadius(config_));
  });
  addScan(scan, T_world_scan, matches);
}

void StaticProbability::addScan(const std::vector<Eigen::Vector3f>& scan,
                                const Eigen::Isometry3d& T_world_scan, const ScanMatches& matches) {
  const float search = searchRadius(config_);
  if (matches.match.size() != scan.size() || !(matches.radius_m >= search))
    throw std::invalid_argument("StaticProbability::addScan: matches of another scan or radius");
  if (scan.size() > std::numeric_limits<uint32_t>::max())
    throw std::invalid_argument("StaticProbability::addScan: more than 2^32 - 1 scan points");
  stats_ = {};
  const auto corr = static_cast<float>(config_.correspondence_m);
  const float corr2 = corr * corr;
  tbb::task_arena arena(config_.num_threads > 0 ? config_.num_threads : tbb::task_arena::automatic);
  // The map points this scan updates; rep_ holds each one's representative scan point meanwhile.
  std::vector<std::size_t> touched;
  if (config_.one_update_per_map_point_per_scan) {
    // Each scan point offers itself to its map point; the smallest key wins whatever the
    // threads' order, so the updates equal those of a pass in scan-point order. rep_ holds the
    // scan point, its key is found again from the matches (4 bytes a map point, not 8).
    const auto keyOf = [&](uint32_t j) {
      const float d2 = matches.match[j].distance_sq;
      return representativeKey(d2 <= corr2, d2, j);
    };
    tbb::enumerable_thread_specific<std::vector<std::size_t>> firsts;
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, scan.size(), 4096),
          [&](const tbb::blocked_range<std::size_t>& r) {
            auto& mine = firsts.local();
            for (std::size_t j = r.begin(); j != r.end(); ++j) {
              const int m = matches.within(j, search);
              if (m < 0) continue;
              const auto self = static_cast<uint32_t>(j);
              const uint64_t key = keyOf(self);
              std::atomic_ref<uint32_t> slot(rep_[static_cast<std::size_t>(m)]);
              uint32_t old = slot.load(std::memory_order_relaxed);
              while ((old == kNoRepresentative || key < keyOf(old)) &&
                     !slot.compare_exchange_weak(old, self, std::memory_order_relaxed)) {
              }
              if (old == kNoRepresentative) mine.push_back(static_cast<std::size_t>(m));
            }
          });
    });
    for (auto& part : firsts) touched.insert(touched.end(), part.begin(), part.end());
    const std::size_t updated_in = arena.execute([&] {
      return tbb::parallel_reduce(
          tbb::blocked_range<std::size_t>(0, touched.size(), 4096), std::size_t{0},
          [&](const tbb::blocked_range<std::size_t>& r, std::size_t in) {
            for (std::size_t k = r.begin(); k != r.end(); ++k) {
              const std::size_t i = touched[k];
              const bool is_in = matches.match[rep_[i]].distance_sq <= corr2;
              update(i, is_in, rStar(scan[rep_[i]], config_.r_max_m));
              in += is_in;
            }
            return in;
          },
          std::plus<>());
    });
    stats_.in = updated_in;
    stats_.out = touched.size() - updated_in;
  } else {
    // One update per scan point, in scan-point order (a map point may be updated repeatedly).
    for (std::size_t j = 0; j < scan.size(); ++j) {
      const int m = matches.within(j, search);
      if (m < 0) continue;
      const auto i = static_cast<std::size_t>(m);
      const bool in = matches.match[j].distance_sq <= corr2;
      update(i, in, rStar(scan[j], config_.r_max_m));
      ++(in ? stats_.in : stats_.out);
      if (rep_[i] == kNoRepresentative) touched.push_back(i);
      rep_[i] = 0;
    }
  }
  if (config_.free_space_evidence && !scan.empty()) {
    // Free space: P <- alpha P for map points this scan saw through and did not update.
    const FreeSpaceEvidenceConfig& f = config_.free_space;
    const SphericalImage image =
        f.along_rays ? SphericalImage({}, f.image) : SphericalImage(scan, f.image);
    const RayImage rays = f.along_rays ? RayImage(scan, f.rays) : RayImage({}, f.rays);
    const Eigen::Isometry3f T_sw = T_world_scan.inverse().cast<float>();
    const float lo2 = f.min_range_m * f.min_range_m, hi2 = f.max_range_m * f.max_range_m;
    const auto alpha = static_cast<float>(config_.alpha);
    std::vector<uint8_t> seen(map_.size(), 0);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, map_.size(), 8192),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                            if (rep_[i] != kNoRepresentative) continue;
                            const Eigen::Vector3f p = T_sw * map_[i];
                            const float d2 = p.squaredNorm();
                            if (d2 < lo2 || d2 > hi2) continue;
                            const float d = std::sqrt(d2);
                            if (f.along_rays
                                    ? rays.seenThrough(p)
                                    : image.minRangeAt(p) > d + f.margin_m + f.margin_per_m * d) {
                              p_[i] *= alpha;
                              seen[i] = 1;
                            }
                          }
                        });
    });
    stats_.seen_through = static_cast<std::size_t>(std::count(seen.begin(), seen.end(), 1));
  }
  for (const std::size_t i : touched) rep_[i] = kNoRepresentative;
}

std::vector<uint8_t> StaticProbability::isStatic() const {
  std::vector<uint8_t> out(p_.size());
  const auto tau = static_cast<float>(config_.tau_s);
  for (std::size_t i = 0; i < p_.size(); ++i) out[i] = p_[i] >= tau;
  return out;
}

}  // namespace unilips::fusion

namespace unilips::fusion {

std::size_t dropShortLivedMovable(const std::vector<uint16_t>& labels,
                                  const std::vector<uint32_t>& observations,
                                  std::size_t max_observations, std::vector<uint8_t>& is_static) {
  if (labels.size() != is_static.size() || observations.size() != is_static.size())
    throw std::invalid_argument("dropShortLivedMovable: labels, observations and flags differ");
  if (max_observations == 0) return 0;
  std::size_t dropped = 0;
  for (std::size_t m = 0; m < is_static.size(); ++m)
    if (is_static[m] && core::isMovable(labels[m]) && observations[m] <= max_observations) {
      is_static[m] = 0;
      ++dropped;
    }
  return dropped;
}

}  // namespace unilips::fusion
