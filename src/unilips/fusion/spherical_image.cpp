#include "unilips/fusion/spherical_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace unilips::fusion {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kNone = std::numeric_limits<float>::max();

float elevation(const Eigen::Vector3f& p) {
  return fastAtan2(p.z(), std::sqrt(p.x() * p.x() + p.y() * p.y()));
}

// In-place min filter of width 2w+1 along one axis of a rows x cols image (wrapping columns
// when `wrap`, clamping otherwise); `stride` steps along the axis, `n` its length.
void minFilter(std::vector<float>& img, int lines, int n, int line_step, int stride, int w,
               bool wrap) {
  std::vector<float> line(static_cast<std::size_t>(n));
  for (int l = 0; l < lines; ++l) {
    float* base = img.data() + static_cast<std::ptrdiff_t>(l) * line_step;
    for (int i = 0; i < n; ++i) line[i] = base[static_cast<std::ptrdiff_t>(i) * stride];
    for (int i = 0; i < n; ++i) {
      float m = kNone;
      for (int d = -w; d <= w; ++d) {
        int k = i + d;
        if (wrap)
          k = (k + n) % n;
        else if (k < 0 || k >= n)
          continue;
        m = std::min(m, line[k]);
      }
      base[static_cast<std::ptrdiff_t>(i) * stride] = m;
    }
  }
}

}  // namespace

float fastAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = std::max(ax, ay);
  if (hi == 0.f) return 0.f;
  const float t = std::min(ax, ay) / hi, t2 = t * t;
  float a = t * (0.99986600f +
                 t2 * (-0.33029950f + t2 * (0.18014100f + t2 * (-0.08513300f + t2 * 0.02083510f))));
  if (ay > ax) a = 0.5f * kPi - a;
  if (x < 0.f) a = kPi - a;
  return y < 0.f ? -a : a;
}

SphericalImage::SphericalImage(const std::vector<Eigen::Vector3f>& scan,
                               const SphericalImageConfig& c) {
  const float res = c.res_deg * kPi / 180.f;
  inv_res_ = 1.f / res;
  cols_ = static_cast<int>(std::ceil(2.f * kPi * inv_res_));
  const float min_sq = c.min_range_m * c.min_range_m;
  float lo = kNone, hi = -kNone;
  for (const auto& p : scan) {
    if (!(p.squaredNorm() >= min_sq) || !p.allFinite()) continue;
    const float e = elevation(p);
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  if (lo > hi) return;
  el_min_ = lo - 0.5f * res;  // the vertical field of view is the scan's own
  rows_ = static_cast<int>((hi - el_min_) * inv_res_) + 1;
  range_.assign(static_cast<std::size_t>(rows_) * cols_, kNone);
  for (const auto& p : scan) {
    const float r2 = p.squaredNorm();
    if (!(r2 >= min_sq) || !p.allFinite()) continue;
    const int px = pixelOf(p);
    if (px >= 0) range_[px] = std::min(range_[px], std::sqrt(r2));
  }
  const int w = std::max(0, c.neighbourhood_px);
  minFilter(range_, rows_, cols_, cols_, 1, w, true);   // along azimuth, wrapping
  minFilter(range_, cols_, rows_, 1, cols_, w, false);  // along elevation
  for (float& v : range_)
    if (v == kNone) v = 0.f;
}

int SphericalImage::pixelOf(const Eigen::Vector3f& p) const {
  const int row = static_cast<int>(std::floor((elevation(p) - el_min_) * inv_res_));
  if (row < 0 || row >= rows_) return -1;
  int col = static_cast<int>((fastAtan2(p.y(), p.x()) + kPi) * inv_res_);
  col = col >= cols_ ? col - cols_ : (col < 0 ? col + cols_ : col);
  return row * cols_ + col;
}

float SphericalImage::minRangeAt(const Eigen::Vector3f& p) const {
  if (range_.empty()) return 0.f;
  const int px = pixelOf(p);
  return px < 0 ? 0.f : range_[px];
}

}  // namespace unilips::fusion
