#include "unilips/outputs/scan_semantics.hpp"

#include <algorithm>
#include <cmath>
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

MapReadout readOffMaps(const std::vector<Eigen::Vector3f>& scan_sensor,
                       const Eigen::Isometry3d& T_world_scan, const fusion::MapIndex& map,
                       const fusion::ScanMatches& matches, const std::vector<uint8_t>& refined,
                       const std::vector<uint16_t>* map_labels, const std::vector<uint16_t>& lifted,
                       const ScanSemanticsConfig& config, double no_correspondence_m) {
  const bool semantics = map_labels != nullptr;
  if (refined.size() != map.size() || (semantics && map_labels->size() != map.size()))
    throw std::invalid_argument("readOffMaps: one flag and label per map point expected");
  if ((semantics && !lifted.empty() && lifted.size() != scan_sensor.size()) ||
      matches.match.size() != scan_sensor.size())
    throw std::invalid_argument("readOffMaps: lifted labels or matches and scan differ in size");
  // Radii as the separate queries square them (float), m.
  const auto r_sem = static_cast<float>(config.correspondence_m);
  const auto r_gap = static_cast<float>(no_correspondence_m);
  if (!(r_sem >= 0.f) || !(r_gap >= 0.f) || !std::isfinite(r_sem) || !std::isfinite(r_gap))
    throw std::invalid_argument("readOffMaps: radii must be finite and >= 0");
  const float r_sem2 = r_sem * r_sem, r_gap2 = r_gap * r_gap;
  const float r_max = semantics ? std::max(r_sem, r_gap) : r_gap;
  if (!(matches.radius_m >= r_max))
    throw std::invalid_argument("readOffMaps: matches searched a smaller radius");
  const Eigen::Isometry3f T = T_world_scan.cast<float>();
  MapReadout out;
  out.candidate.assign(scan_sensor.size(), 0);
  if (semantics) {
    out.propagated.assign(scan_sensor.size(), 0);
    out.refined.assign(scan_sensor.size(), 0);
  }
  for (std::size_t k = 0; k < scan_sensor.size(); ++k) {
    // The nearest map point within r_max (the nearest within a smaller radius when it lies
    // inside it). When it is in M_refined it is M_refined's nearest too (ties go to the smaller
    // index in both); otherwise M_refined is searched.
    fusion::MapIndex::NearestTwo nn;
    nn.all = matches.within(k, r_max);
    nn.all_d2 = matches.match[k].distance_sq;
    if (nn.all >= 0 && refined[static_cast<std::size_t>(nn.all)]) {
      nn.sub = nn.all;
      nn.sub_d2 = nn.all_d2;
    } else if (nn.all >= 0) {
      nn = map.nearestTwo(T * scan_sensor[k], r_max, refined);
    }
    out.candidate[k] = !(nn.sub >= 0 && nn.sub_d2 <= r_gap2);
    if (!semantics) continue;
    const uint16_t guess = lifted.empty() ? 0 : lifted[k];
    const auto fromMap = [&](int m, float d2) {
      const uint16_t l = m >= 0 && d2 <= r_sem2 ? (*map_labels)[static_cast<std::size_t>(m)] : 0;
      return l != 0 ? l : guess;
    };
    out.propagated[k] = fromMap(nn.all, nn.all_d2);
    out.refined[k] = fromMap(nn.sub, nn.sub_d2);
  }
  return out;
}

}  // namespace unilips::outputs
