#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "unilips/fusion/map_index.hpp"

namespace unilips::fusion {

ScanMatches matchScan(const MapIndex& map, const std::vector<Eigen::Vector3f>& scan_sensor,
                      const Eigen::Isometry3f& T_world_scan, float radius_m) {
  ScanMatches out;
  out.radius_m = radius_m;
  out.match.resize(scan_sensor.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, scan_sensor.size(), 2048),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      MapIndex::Cursor cursor;  // consecutive points share blocks of cells
                      for (std::size_t j = r.begin(); j != r.end(); ++j) {
                        ScanMatches::Match& m = out.match[j];
                        m.index = map.nearest(T_world_scan * scan_sensor[j], radius_m,
                                              &m.distance_sq, cursor);
                        if (m.index < 0) m.distance_sq = 0.f;
                      }
                    });
  return out;
}

}  // namespace unilips::fusion
