#pragma once
// A LiDAR sweep in its sensor frame: positions (m), intensity (0..1) and per-point time (s,
// relative to the sweep start). Structure of arrays so stages can pass xyz alone to a KD-tree.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace unilips::core {

struct PointCloud {
  std::vector<Eigen::Vector3f> xyz;  // metres, sensor frame
  std::vector<float> intensity;      // reflectance, 0..1
  std::vector<float> time_s;         // seconds since sweep start; empty when unknown

  std::size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  bool hasTime() const { return !time_s.empty() && time_s.size() == xyz.size(); }
  void reserve(std::size_t n) {
    xyz.reserve(n);
    intensity.reserve(n);
    time_s.reserve(n);
  }
  void push_back(const Eigen::Vector3f& p, float i, float t) {
    xyz.push_back(p);
    intensity.push_back(i);
    time_s.push_back(t);
  }
};

}  // namespace unilips::core
