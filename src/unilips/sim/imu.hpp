#pragma once
// IMU model: specific force and angular rate of the ego body with white noise and slowly
// drifting biases (random walk), sampled at a fixed rate.
#include <cstdint>
#include <vector>

#include "unilips/core/imu.hpp"
#include "unilips/sim/path.hpp"

namespace unilips::sim {

struct ImuNoise {
  double rate_hz = 100;
  double accel_noise_m_s2 = 0.03;   // white noise per sample, 1 sigma
  double gyro_noise_rad_s = 0.002;  // white noise per sample, 1 sigma
  double accel_bias_m_s2 = 0.02;    // initial bias, 1 sigma per axis
  double gyro_bias_rad_s = 0.0005;  // initial bias, 1 sigma per axis
  double accel_bias_walk = 0.002;   // bias random walk, m/s^2 per sqrt(s)
  double gyro_bias_walk = 0.0001;   // bias random walk, rad/s per sqrt(s)
};

// Samples on [t0, t1] (s). Gravity is -z in the world; at rest the accelerometer reads +g z.
std::vector<core::ImuSample> simulateImu(const Trajectory& body, double t0, double t1,
                                         const ImuNoise& noise, uint64_t seed);

}  // namespace unilips::sim
