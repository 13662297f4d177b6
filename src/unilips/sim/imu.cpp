#include "unilips/sim/imu.hpp"

#include <cmath>

#include "unilips/sim/random.hpp"

namespace unilips::sim {

std::vector<core::ImuSample> simulateImu(const Trajectory& body, double t0, double t1,
                                         const ImuNoise& noise, uint64_t seed) {
  const double dt = 1.0 / noise.rate_hz;
  const int n = static_cast<int>(std::floor((t1 - t0) / dt + 1e-9)) + 1;
  CounterRng init(seed, 0x1A, 0);
  auto gauss3 = [](CounterRng& r) { return Eigen::Vector3d(r.normal(), r.normal(), r.normal()); };
  Eigen::Vector3d ba = noise.accel_bias_m_s2 * gauss3(init);
  Eigen::Vector3d bg = noise.gyro_bias_rad_s * gauss3(init);
  const Eigen::Vector3d g(0, 0, -core::kGravity_m_s2);
  std::vector<core::ImuSample> out(n);
  for (int k = 0; k < n; ++k) {
    CounterRng rng(seed, 0x1B, static_cast<uint64_t>(k));
    const double t = t0 + k * dt;
    const Eigen::Isometry3d T = body.pose(t);
    const Motion m = body.motion(t);
    out[k].t = t;
    out[k].accel_m_s2 =
        T.rotation().transpose() * (m.accel_world - g) + ba + noise.accel_noise_m_s2 * gauss3(rng);
    out[k].gyro_rad_s = m.omega_body + bg + noise.gyro_noise_rad_s * gauss3(rng);
    ba += noise.accel_bias_walk * std::sqrt(dt) * gauss3(rng);
    bg += noise.gyro_bias_walk * std::sqrt(dt) * gauss3(rng);
  }
  return out;
}

}  // namespace unilips::sim
