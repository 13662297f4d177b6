#include "unilips/outputs/densify/seen_through.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace unilips::densify {
namespace {

const CullingConfig& validated(const SeenThroughConfig& c, const CullingConfig& culling) {
  auto bad_bin = [](double deg) { return !(deg > 0.0 && deg <= 360.0); };
  if (bad_bin(c.azimuth_bin_deg) || bad_bin(c.elevation_bin_deg) ||
      bad_bin(culling.azimuth_bin_deg) || bad_bin(culling.elevation_bin_deg))
    throw std::invalid_argument("RawScanBins: bin sizes must lie in (0, 360] deg");
  if (!(c.base_m >= 0.0) || !(c.alpha >= 0.0) || !(c.min_range_m >= 0.0))
    throw std::invalid_argument("RawScanBins: thresholds must be >= 0");
  return culling;
}

// Culling bin k (of `size` over `span` rad) -> the free-space bin of `step` rad holding its
// centre; `count` free-space bins in all.
std::vector<uint32_t> coarser(int size, double fine_step, double step, uint32_t& count) {
  count = static_cast<uint32_t>(std::ceil(fine_step * size / step - 1e-9));
  std::vector<uint32_t> out(static_cast<std::size_t>(size));
  for (int k = 0; k < size; ++k)
    out[static_cast<std::size_t>(k)] =
        std::min(count - 1, static_cast<uint32_t>((k + 0.5) * fine_step / step));
  return out;
}

}  // namespace

RawScanBins::RawScanBins(const std::vector<Eigen::Vector3f>& raw, const SeenThroughConfig& c,
                         const CullingConfig& culling)
    : config_(c),
      culling_azimuth_deg_(culling.azimuth_bin_deg),
      culling_elevation_deg_(culling.elevation_bin_deg),
      culling_grid_(validated(c, culling)),
      inv_culling_cols_(1.0 / culling_grid_.cols) {
  constexpr double kDeg = detail::kPiD / 180.0;
  uint32_t rows = 0;
  col_of_ =
      coarser(culling_grid_.cols, culling.azimuth_bin_deg * kDeg, c.azimuth_bin_deg * kDeg, cols_);
  row_of_ = coarser(culling_grid_.rows, culling.elevation_bin_deg * kDeg,
                    c.elevation_bin_deg * kDeg, rows);
  nearest_m_.resize(static_cast<std::size_t>(rows) * cols_);
  reset(raw);
}

void RawScanBins::reset(const std::vector<Eigen::Vector3f>& raw) {
  std::fill(nearest_m_.begin(), nearest_m_.end(), std::numeric_limits<float>::infinity());
  const auto min_range = static_cast<float>(config_.min_range_m);
  const auto cols = static_cast<uint32_t>(culling_grid_.cols);
  raw_bins_.resize(raw.size());
  culling_grid_.binsOf(raw.data(), raw.size(), raw_bins_.data());
  row_lo_ = std::numeric_limits<uint32_t>::max(), row_hi_ = 0;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const float r = raw[k].norm();
    if (!(r >= min_range) || !std::isfinite(r)) continue;
    const uint32_t b = raw_bins_[k];
    const uint32_t row = row_of_[b / cols];
    row_lo_ = std::min(row_lo_, row), row_hi_ = std::max(row_hi_, row);
    float& nearest = nearest_m_[static_cast<std::size_t>(row) * cols_ + col_of_[b % cols]];
    nearest = std::min(nearest, r);
  }
}

std::pair<std::size_t, std::size_t> RawScanBins::writeNearest(float* out,
                                                              std::size_t stride) const {
  // row_of_ never decreases: the culling rows of free-space rows [row_lo_, row_hi_] are
  // consecutive.
  const auto rows = static_cast<std::size_t>(culling_grid_.rows);
  const auto cols = static_cast<std::size_t>(culling_grid_.cols);
  std::size_t first = rows, end = 0;
  for (std::size_t row = 0; row < rows; ++row) {
    if (row_of_[row] < row_lo_ || row_of_[row] > row_hi_) continue;
    first = std::min(first, row), end = row + 1;
    const float* nearest = nearest_m_.data() + static_cast<std::size_t>(row_of_[row]) * cols_;
    float* line = out + row * cols * stride;
    for (std::size_t col = 0; col < cols; ++col) line[col * stride] = nearest[col_of_[col]];
  }
  if (first >= end) return {0, 0};
  return {first * cols, end * cols};
}

bool RawScanBins::builtWith(const SeenThroughConfig& c, const CullingConfig& culling) const {
  return c.enabled == config_.enabled && c.azimuth_bin_deg == config_.azimuth_bin_deg &&
         c.elevation_bin_deg == config_.elevation_bin_deg && c.base_m == config_.base_m &&
         c.alpha == config_.alpha && c.min_range_m == config_.min_range_m &&
         culling.azimuth_bin_deg == culling_azimuth_deg_ &&
         culling.elevation_bin_deg == culling_elevation_deg_;
}

}  // namespace unilips::densify
