// detail::toSensor. This file is compiled with -fno-math-errno and -fno-trapping-math
// (CMakeLists.txt), which change no result but let the loops below vectorise: the square root
// need not set errno. The expressions are those of gather() in the order Eigen evaluates them:
// its 3 x 3 product takes rows 0 and 1 as one packet, (R(i,0) d0 + R(i,1) d1) + R(i,2) d2, and
// row 2 alone, R(2,0) d0 + (R(2,1) d1 + R(2,2) d2); |d|^2 is (d0^2 + d1^2) + d2^2 and the float
// norm sqrt(q0^2 + (q1^2 + q2^2)). The AVX2 and AVX-512 copies fuse no multiply-add
// (core/simd_clones.hpp), so they round as the portable one does. The test (SensorLanes.*) checks
// every result against Eigen's, to the bit, so a change of Eigen's order would show there.
#include "unilips/outputs/densify/sensor_lanes.hpp"

#include <algorithm>
#include <cmath>

#include "unilips/core/simd_clones.hpp"

namespace unilips::densify::detail {
namespace {

UNILIPS_SIMD_CLONES void sensorLanes(const SensorFrame& f, const float* __restrict x,
                                     const float* __restrict y, const float* __restrict z,
                                     std::size_t n, float* __restrict qx, float* __restrict qy,
                                     float* __restrict qz, float* __restrict range_m,
                                     double* __restrict d2) {
  const double r0 = f.r[0], r1 = f.r[1], r2 = f.r[2], r3 = f.r[3], r4 = f.r[4], r5 = f.r[5],
               r6 = f.r[6], r7 = f.r[7], r8 = f.r[8];
  const double tx = f.t[0], ty = f.t[1], tz = f.t[2];
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = static_cast<double>(x[k]) - tx, dy = static_cast<double>(y[k]) - ty,
                 dz = static_cast<double>(z[k]) - tz;
    const auto a = static_cast<float>(r0 * dx + r1 * dy + r2 * dz);
    const auto b = static_cast<float>(r3 * dx + r4 * dy + r5 * dz);
    const auto c = static_cast<float>(r6 * dx + (r7 * dy + r8 * dz));
    qx[k] = a, qy[k] = b, qz[k] = c;
    range_m[k] = std::sqrt(a * a + (b * b + c * c));
    d2[k] = dx * dx + dy * dy + dz * dz;
  }
}

}  // namespace

SensorFrame::SensorFrame(const Eigen::Isometry3d& T_world_lidar) {
  const Eigen::Matrix3d R = T_world_lidar.rotation().transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[3 * i + j] = R(i, j);
  for (int i = 0; i < 3; ++i) t[i] = T_world_lidar.translation()(i);
}

std::size_t toSensor(const SensorFrame& frame, const float* x, const float* y, const float* z,
                     std::size_t n, double r2, bool whole, float* qx, float* qy, float* qz,
                     float* range_m, uint32_t* offset) {
  std::size_t taken = 0;
  alignas(32) double d2[kSensorChunk];
  for (std::size_t begin = 0; begin < n; begin += kSensorChunk) {
    const std::size_t m = std::min(kSensorChunk, n - begin);
    float *ox = qx + taken, *oy = qy + taken, *oz = qz + taken, *orange = range_m + taken;
    uint32_t* ooffset = offset + taken;
    sensorLanes(frame, x + begin, y + begin, z + begin, m, ox, oy, oz, orange, d2);
    if (whole) {
      for (std::size_t k = 0; k < m; ++k) ooffset[k] = static_cast<uint32_t>(begin + k);
      taken += m;
      continue;
    }
    // Packed in place, without a branch per point.
    std::size_t o = 0;
    for (std::size_t k = 0; k < m; ++k) {
      ox[o] = ox[k], oy[o] = oy[k], oz[o] = oz[k], orange[o] = orange[k];
      ooffset[o] = static_cast<uint32_t>(begin + k);
      o += d2[k] <= r2 ? 1 : 0;
    }
    taken += o;
  }
  return taken;
}

}  // namespace unilips::densify::detail
