#pragma once
// Ours: the raw scan as free-space evidence for the dense frame. A map or tracked-object point
// lies in some direction of the current scan; when every return of the scan in that direction
// ends well beyond the point, the beams passed through where the point is: at this time that
// place is empty (a ghost left by a moving object, a tracked object's points placed a little off
// its silhouette, map points smeared past an edge by pose error). The occlusion culling cannot
// catch these: it keeps what is nearest in a bin, and a point in free space is nearer than the
// return behind it.
//
// Directions are spherical bins sized to about one beam of the scan in each axis, so a bin holds
// about one return; a bin without returns gives no evidence. They are unions of the occlusion
// culling's bins (each culling bin belongs to the free-space bin holding its centre), so the
// culling's last pass can apply the test from the bin and range it already has.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "unilips/outputs/densify/spherical_bins.hpp"

namespace unilips::densify {

struct SeenThroughConfig {
  bool enabled = true;
  double azimuth_bin_deg = 0.2;    // about one HDL-64 azimuth step at 10 Hz, deg
  double elevation_bin_deg = 0.4;  // about one HDL-64 ring spacing, deg
  // p at range r is seen through when the nearest return in its bin is farther than
  // r + base_m + alpha r (the culling's T(r), so the same slack for grazing surfaces), m.
  double base_m = 1.0;
  double alpha = 0.05;
  double min_range_m = 0.5;  // returns nearer than this (the car itself) give no evidence, m
};

class RawScanBins {
 public:
  // raw_sensor: the scan in its sensor frame; culling: the bins of the culling this test goes
  // with. Throws std::invalid_argument on a bin size outside (0, 360] deg or a negative
  // threshold.
  RawScanBins(const std::vector<Eigen::Vector3f>& raw_sensor, const SeenThroughConfig& config,
              const CullingConfig& culling = {});
  // The bins of another scan with the same configuration (the memory is reused).
  void reset(const std::vector<Eigen::Vector3f>& raw_sensor);
  // Whether these bins were built with this configuration (the culling's bin sizes included).
  bool builtWith(const SeenThroughConfig& config, const CullingConfig& culling) const;
  // True when the scan saw through p (sensor frame) by the rule above.
  bool seenThrough(const Eigen::Vector3f& p_sensor) const {
    return seenThroughInBin(culling_grid_.binOf(p_sensor), p_sensor.norm());
  }
  // The same for a point already binned by the culling (detail::BinGrid of `culling`), at
  // range_m from the sensor (inline: the dense frame's gather asks it for every visible point).
  bool seenThroughInBin(uint32_t culling_bin, float range_m) const;
  // The rule given the nearest return of the point's free-space bin (+inf when it is empty):
  // seenThroughInBin(bin, r) == seenThroughAt(nearest of bin's free-space bin, r).
  bool seenThroughAt(float nearest_m, float range_m) const;
  // The nearest return of the free-space bin holding each culling bin, written to
  // out[bin * stride] for the bins of the culling rows whose free-space rows hold returns;
  // every other bin's is +inf and not written. Returns those bins, [first, end) (empty when the
  // scan has none): the caller's table must hold +inf outside them.
  std::pair<std::size_t, std::size_t> writeNearest(float* out, std::size_t stride) const;

 private:
  SeenThroughConfig config_;
  double culling_azimuth_deg_, culling_elevation_deg_;
  detail::BinGrid culling_grid_;
  double inv_culling_cols_;                // 1 / culling columns: a bin's row without a division
  std::vector<uint32_t> row_of_, col_of_;  // culling row / column -> free-space row / column
  uint32_t cols_ = 0;                      // free-space columns
  std::vector<float> nearest_m_;           // per free-space bin, +inf when empty
  std::vector<uint32_t> raw_bins_;         // reset()'s culling bin per raw point (kept memory)
  uint32_t row_lo_ = 1, row_hi_ = 0;       // free-space rows holding returns (none: lo > hi)
};

inline bool RawScanBins::seenThroughAt(float nearest, float r) const {
  if (!std::isfinite(r) || !(r > 0.f)) return false;
  const float beyond = r + static_cast<float>(config_.base_m + config_.alpha * r);
  return std::isfinite(nearest) && nearest > beyond;  // an empty bin gives no evidence
}

inline bool RawScanBins::seenThroughInBin(uint32_t culling_bin, float r) const {
  if (!std::isfinite(r) || !(r > 0.f)) return false;
  // (bin + 0.5) / cols lies at least 0.5 / cols from an integer, far above the rounding.
  const auto row = static_cast<uint32_t>((culling_bin + 0.5) * inv_culling_cols_);
  const uint32_t col = culling_bin - row * static_cast<uint32_t>(culling_grid_.cols);
  return seenThroughAt(nearest_m_[static_cast<std::size_t>(row_of_[row]) * cols_ + col_of_[col]],
                       r);
}

}  // namespace unilips::densify
