#pragma once
// World map points to the sensor frame, a chunk at a time (internal to the densify module): the
// arithmetic of StaticMapTiles::gather() -- d = p.cast<double>() - t, q = (R_lidar_world d)
// cast to float, taken when |d|^2 <= R^2 -- on axis arrays, built so that the loop vectorises
// (sensor_lanes.cpp). The results are those of the Eigen expressions, to the bit.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>

namespace unilips::densify::detail {

struct SensorFrame {
  explicit SensorFrame(const Eigen::Isometry3d& T_world_lidar);
  double r[9];  // R_lidar_world, row-major
  double t[3];  // sensor position in the world, m
};

// The sensor-frame points of the world points (x[k], y[k], z[k]), k in [0, n) (given by axis,
// as StaticMapTiles keeps them), those with |d|^2 <= r2 only unless `whole` (every one taken),
// packed in order into qx, qy, qz, with their ranges |q| (float, as Eigen's norm()) in range_m
// and their offsets k in offset. Each output array holds at least n values. Returns how many
// were taken.
std::size_t toSensor(const SensorFrame& frame, const float* x, const float* y, const float* z,
                     std::size_t n, double r2, bool whole, float* qx, float* qy, float* qz,
                     float* range_m, uint32_t* offset);

// Points taken per call of toSensor at most when its arrays live on the caller's stack.
constexpr std::size_t kSensorChunk = 256;

}  // namespace unilips::densify::detail
