#include "unilips/dynamics/range_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "unilips/core/atan_lanes.hpp"
#include "unilips/dynamics/range_image_lanes.hpp"

namespace unilips::dynamics {
namespace {

using core::detail::kPi;

// Elevation of a sensor-frame direction, rad.
float elevationOf(const Eigen::Vector3f& p) {
  return fastAtan2(p.z(), std::sqrt(p.x() * p.x() + p.y() * p.y()));
}

// acc[c] = min(acc[c], in[c]), c < n.
void minInto(const float* in, std::size_t n, float* acc) {
  for (std::size_t c = 0; c < n; ++c) acc[c] = std::min(acc[c], in[c]);
}

// Column of an azimuth in [-pi, pi]; wraps so that every azimuth has a column.
int columnOf(float azimuth, float res_rad, int cols) {
  const int c = static_cast<int>((azimuth + kPi) / res_rad);
  return c >= cols ? c - cols : (c < 0 ? c + cols : c);
}

// out[c] = min of in[c .. c + 2w], c < n (in holds n + 2w values).
void minOfShifts(const float* in, std::size_t n, int w, float* out) {
  std::copy(in, in + n, out);
  for (int d = 1; d <= 2 * w; ++d) minInto(in + d, n, out);
}

}  // namespace

float fastAtan2(float y, float x) {
  return core::detail::atan2Lanes(y, x);
}

float RangeImage::at(const Eigen::Vector3f& p) const {
  if (min_range.empty()) return 0.f;
  const int row = static_cast<int>(std::floor((elevationOf(p) - el_min_rad) / res_rad));
  if (row < 0 || row >= rows) return 0.f;
  return min_range[static_cast<std::size_t>(row) * cols +
                   columnOf(fastAtan2(p.y(), p.x()), res_rad, cols)];
}

RangeImage buildRangeImage(const core::PointCloud& scan, const RangeImageConfig& config) {
  RangeImage img;
  img.res_rad = config.res_deg * kPi / 180.f;
  img.cols = static_cast<int>(std::ceil(2.f * kPi / img.res_rad));
  // Per point its squared range, elevation and column, vectorised (range_image_lanes.hpp).
  const std::size_t n = scan.size();
  std::vector<float> r_sq(n), el(n);
  std::vector<int32_t> col(n), row(n);
  detail::scanAngles(scan.xyz.data(), n, img.res_rad, img.cols, r_sq.data(), el.data(), col.data());
  // The vertical field of view comes from the scan itself.
  float el_lo = std::numeric_limits<float>::max(), el_hi = std::numeric_limits<float>::lowest();
  const float min_sq = config.min_range_m * config.min_range_m;
  const auto used = [&](std::size_t i) { return r_sq[i] >= min_sq; };  // NaN is not
  for (std::size_t i = 0; i < n; ++i) {
    if (!used(i)) continue;
    el_lo = std::min(el_lo, el[i]);
    el_hi = std::max(el_hi, el[i]);
  }
  if (el_lo > el_hi) return img;
  img.el_min_rad = el_lo - 0.5f * img.res_rad;
  img.rows = static_cast<int>((el_hi - img.el_min_rad) / img.res_rad) + 1;
  const std::size_t n_px = static_cast<std::size_t>(img.rows) * img.cols;
  constexpr float kNone = std::numeric_limits<float>::max();
  std::vector<float> raw(n_px, kNone);
  detail::rowsOf(el.data(), n, img.el_min_rad, img.res_rad, img.rows, row.data());
  for (std::size_t i = 0; i < n; ++i) {
    if (!used(i)) continue;
    float& px = raw[static_cast<std::size_t>(row[i]) * img.cols + static_cast<std::size_t>(col[i])];
    px = std::min(px, std::sqrt(r_sq[i]));
  }
  // Separable min filter: along azimuth (wrapping), then along elevation (clamped). Each pass
  // runs over whole rows, a pixel per lane (the minimum is exact in any order).
  const int w = std::max(0, config.neighbourhood_px);
  const std::size_t cols = static_cast<std::size_t>(img.cols);
  std::vector<float> horiz(n_px), padded(cols + 2 * static_cast<std::size_t>(w));
  for (int r = 0; r < img.rows; ++r) {
    const float* line = raw.data() + r * cols;
    // The row with w columns of wrap on each side: pixel c + d is padded[c + w + d].
    for (int d = 0; d < w; ++d) {
      padded[static_cast<std::size_t>(d)] =
          line[(cols - static_cast<std::size_t>(w - d) % cols) % cols];
      padded[cols + static_cast<std::size_t>(w + d)] = line[static_cast<std::size_t>(d) % cols];
    }
    std::copy(line, line + cols, padded.begin() + w);
    minOfShifts(padded.data(), cols, w, horiz.data() + r * cols);
  }
  img.min_range.assign(n_px, 0.f);
  std::vector<float> column_min(cols);
  for (int r = 0; r < img.rows; ++r) {
    const int lo = std::max(0, r - w), hi = std::min(img.rows - 1, r + w);
    std::copy(horiz.data() + lo * cols, horiz.data() + (lo + 1) * cols, column_min.begin());
    for (int rr = lo + 1; rr <= hi; ++rr)
      minInto(horiz.data() + rr * cols, cols, column_min.data());
    float* out = img.min_range.data() + r * cols;
    for (std::size_t c = 0; c < cols; ++c) out[c] = column_min[c] == kNone ? 0.f : column_min[c];
  }
  return img;
}

}  // namespace unilips::dynamics
