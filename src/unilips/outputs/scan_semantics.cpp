#include "unilips/outputs/scan_semantics.hpp"

#include <stdexcept>

namespace unilips::outputs {

ScanSemantics scanSemantics(const std::vector<Eigen::Vector3f>& scan_sensor,
                            const Eigen::Isometry3d& T_world_scan, const fusion::MapIndex& map,
                            const std::vector<uint16_t>& map_labels,
                            const std::vector<uint16_t>& lifted,
                            const ScanSemanticsConfig& config) {
  if (!lifted.empty() && lifted.size() != scan_sensor.size())
    throw std::invalid_argument("scanSemantics: lifted labels and scan differ in size");
  const Eigen::Isometry3f T = T_world_scan.cast<float>();
  const auto radius = static_cast<float>(config.correspondence_m);
  ScanSemantics out;
  out.labels.assign(scan_sensor.size(), 0);
  for (std::size_t k = 0; k < scan_sensor.size(); ++k) {
    const Eigen::Vector3f p = T * scan_sensor[k];
    const int m = map.nearest(p, radius);
    if (m >= 0 && map_labels[static_cast<std::size_t>(m)] != 0) {
      out.labels[k] = map_labels[static_cast<std::size_t>(m)];
      ++out.from_map;
    } else if (!lifted.empty()) {
      out.labels[k] = lifted[k];
    }
  }
  return out;
}

}  // namespace unilips::outputs
