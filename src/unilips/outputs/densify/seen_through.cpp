#include "unilips/outputs/densify/seen_through.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "unilips/outputs/densify/spherical_bins.hpp"

namespace unilips::densify {
namespace {

detail::BinGrid gridOf(const SeenThroughConfig& c) {
  auto bad_bin = [](double deg) { return !(deg > 0.0 && deg <= 360.0); };
  if (bad_bin(c.azimuth_bin_deg) || bad_bin(c.elevation_bin_deg))
    throw std::invalid_argument("RawScanBins: bin sizes must lie in (0, 360] deg");
  if (!(c.base_m >= 0.0) || !(c.alpha >= 0.0) || !(c.min_range_m >= 0.0))
    throw std::invalid_argument("RawScanBins: thresholds must be >= 0");
  CullingConfig bins;
  bins.azimuth_bin_deg = c.azimuth_bin_deg;
  bins.elevation_bin_deg = c.elevation_bin_deg;
  return detail::BinGrid(bins);
}

}  // namespace

RawScanBins::RawScanBins(const std::vector<Eigen::Vector3f>& raw, const SeenThroughConfig& c)
    : config_(c), grid_(gridOf(c)) {
  nearest_m_.assign(grid_.size(), std::numeric_limits<float>::infinity());
  const auto min_range = static_cast<float>(c.min_range_m);
  for (const Eigen::Vector3f& p : raw) {
    const float r = p.norm();
    if (!(r >= min_range) || !std::isfinite(r)) continue;
    float& nearest = nearest_m_[grid_.binOf(p)];
    nearest = std::min(nearest, r);
  }
}

bool RawScanBins::seenThrough(const Eigen::Vector3f& p) const {
  const float r = p.norm();
  if (!std::isfinite(r) || !(r > 0.f)) return false;
  const float beyond = r + static_cast<float>(config_.base_m + config_.alpha * r);
  const float nearest = nearest_m_[grid_.binOf(p)];
  return std::isfinite(nearest) && nearest > beyond;  // an empty bin gives no evidence
}

}  // namespace unilips::densify
