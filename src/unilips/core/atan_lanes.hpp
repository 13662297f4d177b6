#pragma once
// The one definition of the fast atan2's arithmetic (dynamics::fastAtan2, the range images,
// the scans' point times), written without branches so that loops over it vectorise.
#include <algorithm>
#include <cmath>

namespace unilips::core::detail {

constexpr float kPi = 3.14159265358979f;

// Minimax polynomial for atan on [0, 1] (Abramowitz-Stegun style, 11th order, odd terms) with
// octant folding; the operations are selected instead of jumped over.
inline float atan2Lanes(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  const float a = mn / mx, s = a * a;
  float r =
      ((((-0.0117212f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s - 0.33262347f) *
          s +
      0.99997726f;
  r *= a;
  r = ay > ax ? 0.5f * kPi - r : r;
  r = x < 0.f ? kPi - r : r;
  r = y < 0.f ? -r : r;
  return mx == 0.f ? 0.f : r;
}

}  // namespace unilips::core::detail
