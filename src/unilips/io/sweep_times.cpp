// io::sweepPointTimes. This file is compiled with -fno-math-errno and -fno-trapping-math
// (CMakeLists.txt), which change no result but let the loop below vectorise: the division of
// the angle folding may run for lanes whose result is then discarded.
#include <algorithm>
#include <cstddef>

#include "unilips/core/atan_lanes.hpp"
#include "unilips/core/axis_chunks.hpp"
#include "unilips/core/simd_clones.hpp"
#include "unilips/io/sequence.hpp"

namespace unilips::io {
namespace {

using core::detail::atan2Lanes;
using core::detail::kPi;

// AVX2 and AVX-512 copies (8 and 16 lanes) are picked at load time where the CPU has them (no
// fused multiply-add: core/simd_clones.hpp).
UNILIPS_SIMD_CLONES void timeLanes(const float* x, const float* y, std::size_t n, float scale,
                                   float duration, float* t) {
  for (std::size_t i = 0; i < n; ++i)
    t[i] = std::clamp((kPi - atan2Lanes(y[i], x[i])) * scale, 0.0f, duration);
}

}  // namespace

void sweepPointTimes(core::PointCloud& cloud, double duration_s) {
  // The fast atan2 (|error| < 2e-5 rad, 3e-7 s of a 0.1 s sweep; std::atan2f took a fifth of
  // the odometry's time per scan), a block of points at a time.
  const float d = static_cast<float>(std::max(0.0, duration_s));
  const float scale = d / (2.0f * kPi);
  cloud.time_s.resize(cloud.size());
  core::forAxisChunks(
      cloud.xyz.data(), cloud.size(),
      [&](std::size_t begin, std::size_t m, const float* x, const float* y, const float*) {
        timeLanes(x, y, m, scale, d, cloud.time_s.data() + begin);
      });
}

}  // namespace unilips::io
