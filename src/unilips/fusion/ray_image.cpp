#include "unilips/fusion/ray_image.hpp"

#include <algorithm>
#include <cmath>

#include "unilips/fusion/spherical_image.hpp"

namespace unilips::fusion {
namespace {

constexpr float kPi = 3.14159265358979f;

float elevationOf(const Eigen::Vector3f& p) {
  return fastAtan2(p.z(), std::sqrt(p.x() * p.x() + p.y() * p.y()));
}

}  // namespace

RayImage::RayImage(const std::vector<Eigen::Vector3f>& scan, const RayImageConfig& c) : c_(c) {
  res_ = c.res_deg * kPi / 180.f;
  inv_res_ = 1.f / res_;
  cols_ = static_cast<int>(std::ceil(2.f * kPi * inv_res_));
  const float min_sq = c.min_range_m * c.min_range_m;
  float lo = 10.f, hi = -10.f;
  for (const auto& p : scan) {
    if (!(p.squaredNorm() >= min_sq) || !p.allFinite()) continue;
    const float e = elevationOf(p);
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  if (lo > hi) return;
  el_min_ = lo - 0.5f * res_;
  rows_ = static_cast<int>((hi - el_min_) * inv_res_) + 1;
  range_.assign(static_cast<std::size_t>(rows_) * cols_, 0.f);
  dir_.assign(range_.size(), Eigen::Vector3f::Zero());
  for (const auto& p : scan) {
    const float r2 = p.squaredNorm();
    if (!(r2 >= min_sq) || !p.allFinite()) continue;
    const int row = rowOf(elevationOf(p));
    if (row < 0) continue;
    int col = static_cast<int>((fastAtan2(p.y(), p.x()) + kPi) * inv_res_);
    col = std::clamp(col, 0, cols_ - 1);
    const std::size_t px = static_cast<std::size_t>(row) * cols_ + col;
    const float r = std::sqrt(r2);
    if (range_[px] == 0.f || r < range_[px]) {
      range_[px] = r;
      dir_[px] = p / r;
    }
  }
}

int RayImage::rowOf(float elevation) const {
  const int row = static_cast<int>((elevation - el_min_) * inv_res_);
  return row >= 0 && row < rows_ ? row : -1;
}

bool RayImage::seenThrough(const Eigen::Vector3f& p) const {
  if (range_.empty()) return false;
  const float d = p.norm();
  if (!(d > 0.f)) return false;
  const Eigen::Vector3f u = p / d;
  const float e = elevationOf(p);
  const int row = static_cast<int>((e - el_min_) * inv_res_);
  const int col = static_cast<int>((fastAtan2(p.y(), p.x()) + kPi) * inv_res_);
  const int k = std::min(c_.max_half_window_px, static_cast<int>(std::ceil(c_.rho_m / (d * res_))));
  const float rho_sq = c_.rho_m * c_.rho_m;
  const float min_tan = std::tan(c_.min_grazing_deg * kPi / 180.f);
  bool through = false;
  for (int dr = -k; dr <= k; ++dr) {
    const int r = row + dr;
    if (r < 0 || r >= rows_) continue;
    for (int dc = -k; dc <= k; ++dc) {
      const int cc = (col + dc + cols_) % cols_;
      const std::size_t px = static_cast<std::size_t>(r) * cols_ + cc;
      const float R = range_[px];
      if (R == 0.f) continue;
      const Eigen::Vector3f& v = dir_[px];
      const float along = u.dot(v) * d;  // p's position along the ray
      if (along <= 0.f) continue;
      if ((p - along * v).squaredNorm() > rho_sq) continue;  // the ray misses p
      const float grazing_tan = std::max(min_tan, -v.z() / std::sqrt(1.f - v.z() * v.z() + 1e-12f));
      const float margin = c_.margin_m + c_.rho_m / grazing_tan;
      if (R < along - margin) continue;       // it ended in front of p: no evidence
      if (R <= along + margin) return false;  // it ended at p: p was seen
      through = true;
    }
  }
  return through;
}

}  // namespace unilips::fusion
