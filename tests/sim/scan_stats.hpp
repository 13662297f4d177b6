#pragma once
// Statistics that compare simulated and real scans (used by the realism test).
#include <array>
#include <cmath>

#include "unilips/core/point_cloud.hpp"

namespace unilips::sim::testing {

struct ScanStats {
  double points = 0;
  double share_beyond_40m = 0;
  double share_ground = 0;              // z below -1.4 m: the road 1.73 m under the sensor
  std::array<double, 12> range_hist{};  // horizontal range, 10 m bins, last bin 110 m+

  void add(const core::PointCloud& c) {
    points += c.size();
    for (const auto& p : c.xyz) {
      const double r = std::hypot(p.x(), p.y());
      share_beyond_40m += r > 40;
      share_ground += p.z() < -1.4f;
      range_hist[std::min<std::size_t>(11, static_cast<std::size_t>(r / 10))] += 1;
    }
  }
  // Normalises the sums over `scans` scans.
  void finish(int scans) {
    share_beyond_40m /= points;
    share_ground /= points;
    for (double& h : range_hist) h /= points;
    points /= scans;
  }
  double totalVariation(const ScanStats& o) const {
    double tv = 0;
    for (std::size_t i = 0; i < range_hist.size(); ++i)
      tv += std::abs(range_hist[i] - o.range_hist[i]);
    return tv / 2;
  }
};

}  // namespace unilips::sim::testing
