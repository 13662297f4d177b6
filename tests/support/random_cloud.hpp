#pragma once
// Test support: n points drawn uniformly from the cube [-half, half]^3 (m), reproducible by seed.
#include <Eigen/Core>
#include <random>
#include <vector>

namespace unilips::test {

inline std::vector<Eigen::Vector3f> randomCloud(int n, float half, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-half, half);
  std::vector<Eigen::Vector3f> pts(static_cast<std::size_t>(n));
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  return pts;
}

}  // namespace unilips::test
