#include "unilips/dynamics/range_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "unilips/dynamics/atan_lanes.hpp"

namespace unilips::dynamics {
namespace {

using detail::kPi;

// Elevation of a sensor-frame direction, rad.
float elevationOf(const Eigen::Vector3f& p) {
  return fastAtan2(p.z(), std::sqrt(p.x() * p.x() + p.y() * p.y()));
}

// Column of an azimuth in [-pi, pi]; wraps so that every azimuth has a column.
int columnOf(float azimuth, float res_rad, int cols) {
  const int c = static_cast<int>((azimuth + kPi) / res_rad);
  return c >= cols ? c - cols : (c < 0 ? c + cols : c);
}

}  // namespace

float fastAtan2(float y, float x) {
  return detail::atan2Lanes(y, x);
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
  // The vertical field of view comes from the scan itself.
  std::vector<float> el(scan.size());
  float el_lo = std::numeric_limits<float>::max(), el_hi = std::numeric_limits<float>::lowest();
  const float min_sq = config.min_range_m * config.min_range_m;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (scan.xyz[i].squaredNorm() < min_sq) continue;
    el[i] = elevationOf(scan.xyz[i]);
    el_lo = std::min(el_lo, el[i]);
    el_hi = std::max(el_hi, el[i]);
  }
  if (el_lo > el_hi) return img;
  img.el_min_rad = el_lo - 0.5f * img.res_rad;
  img.rows = static_cast<int>((el_hi - img.el_min_rad) / img.res_rad) + 1;
  const std::size_t n_px = static_cast<std::size_t>(img.rows) * img.cols;
  constexpr float kNone = std::numeric_limits<float>::max();
  std::vector<float> raw(n_px, kNone);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f& p = scan.xyz[i];
    const float r_sq = p.squaredNorm();
    if (r_sq < min_sq) continue;
    const int row =
        std::min(img.rows - 1, static_cast<int>((el[i] - img.el_min_rad) / img.res_rad));
    float& px = raw[static_cast<std::size_t>(row) * img.cols +
                    columnOf(fastAtan2(p.y(), p.x()), img.res_rad, img.cols)];
    px = std::min(px, std::sqrt(r_sq));
  }
  // Separable min filter: along azimuth (wrapping), then along elevation (clamped).
  const int w = std::max(0, config.neighbourhood_px);
  std::vector<float> horiz(n_px, kNone);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      float m = kNone;
      for (int d = -w; d <= w; ++d) {
        int cc = c + d;
        cc = cc < 0 ? cc + img.cols : (cc >= img.cols ? cc - img.cols : cc);
        m = std::min(m, raw[static_cast<std::size_t>(r) * img.cols + cc]);
      }
      horiz[static_cast<std::size_t>(r) * img.cols + c] = m;
    }
  img.min_range.assign(n_px, 0.f);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      float m = kNone;
      for (int rr = std::max(0, r - w); rr <= std::min(img.rows - 1, r + w); ++rr)
        m = std::min(m, horiz[static_cast<std::size_t>(rr) * img.cols + c]);
      img.min_range[static_cast<std::size_t>(r) * img.cols + c] = m == kNone ? 0.f : m;
    }
  return img;
}

}  // namespace unilips::dynamics
