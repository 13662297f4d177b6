#include "unilips/outputs/moving_objects.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "unilips/core/kdtree.hpp"
#include "unilips/core/labels.hpp"

namespace unilips::outputs {
namespace {

// Indices of the flagged points and a KD-tree over them (sensor frame).
struct Subset {
  std::vector<std::size_t> index;
  core::KdTree tree;
};

Subset subset(const std::vector<Eigen::Vector3f>& points, const std::vector<uint8_t>& flags) {
  std::vector<std::size_t> index;
  std::vector<Eigen::Vector3f> xyz;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (flags[k]) index.push_back(k), xyz.push_back(points[k]);
  return {std::move(index), core::KdTree(std::move(xyz))};
}

// The moving-* id of a movable class; bicycle and motorcycle (no moving twin in SemanticKITTI)
// become moving-bicyclist and moving-motorcyclist, their riders' moving classes.
uint16_t movingTwin(uint16_t movable) {
  if (movable == core::label::kBicycle) return core::label::kMovingBicyclist;
  if (movable == core::label::kMotorcycle) return core::label::kMovingMotorcyclist;
  return core::toMoving(movable);
}

// Voters for a moving point without a movable label of its own: its nearest moving points
// within the radius, at most this many (a dense object would otherwise cost a radius query of
// hundreds of points per point).
constexpr std::size_t kVoters = 16;

}  // namespace

std::vector<uint8_t> movingObjects(const std::vector<Eigen::Vector3f>& scan_sensor,
                                   const Eigen::Isometry3d& T_world_scan,
                                   const fusion::MapIndex& refined_map,
                                   const MovingObjectsConfig& config) {
  const Eigen::Isometry3f T = T_world_scan.cast<float>();
  const auto gap = static_cast<float>(config.no_correspondence_m);
  std::vector<uint8_t> candidate(scan_sensor.size(), 0);
  for (std::size_t k = 0; k < scan_sensor.size(); ++k)
    candidate[k] = refined_map.nearest(T * scan_sensor[k], gap) < 0;
  return movingFromCandidates(scan_sensor, candidate, config);
}

std::vector<uint8_t> movingFromCandidates(const std::vector<Eigen::Vector3f>& scan_sensor,
                                          const std::vector<uint8_t>& candidate,
                                          const MovingObjectsConfig& config) {
  if (candidate.size() != scan_sensor.size())
    throw std::invalid_argument("movingFromCandidates: sizes differ");
  const Subset c = subset(scan_sensor, candidate);
  std::vector<uint8_t> moving(scan_sensor.size(), 0);
  const auto r = static_cast<float>(config.neighbour_radius_m);
  for (std::size_t j = 0; j < c.index.size(); ++j) {
    // The candidate itself is among its neighbours: "at least n others" = the (n + 1)-th
    // nearest candidate lies within the radius (a k-NN query: dense clusters stay cheap).
    const auto k = static_cast<std::size_t>(std::max(0, config.min_neighbours)) + 1;
    const auto nn = c.tree.knn(c.tree.points()[j], k);
    moving[c.index[j]] = nn.size() == k && nn.back().distance_sq <= r * r;
  }
  return moving;
}

void labelMovingPoints(const std::vector<Eigen::Vector3f>& scan_sensor,
                       const std::vector<uint8_t>& moving, std::vector<uint16_t>& labels,
                       const MovingObjectsConfig& config) {
  if (moving.size() != scan_sensor.size() || labels.size() != scan_sensor.size())
    throw std::invalid_argument("labelMovingPoints: sizes differ");
  const Subset m = subset(scan_sensor, moving);
  const auto r = static_cast<float>(config.neighbour_radius_m);
  std::vector<uint16_t> out(m.index.size());
  for (std::size_t j = 0; j < m.index.size(); ++j) {
    const uint16_t own = core::toStatic(labels[m.index[j]]);
    if (core::isMovable(own)) {
      out[j] = movingTwin(own);
      continue;
    }
    std::map<uint16_t, int> votes;  // ordered: ties go to the smaller id
    for (const auto& nb : m.tree.knn(m.tree.points()[j], kVoters)) {
      if (nb.distance_sq > r * r) break;
      const uint16_t l = core::toStatic(labels[m.index[nb.index]]);
      if (core::isMovable(l)) ++votes[l];
    }
    uint16_t best = core::label::kCar;
    int best_votes = 0;
    for (const auto& [l, v] : votes)
      if (v > best_votes) best = l, best_votes = v;
    out[j] = movingTwin(best);
  }
  for (std::size_t j = 0; j < m.index.size(); ++j) labels[m.index[j]] = out[j];
}

}  // namespace unilips::outputs
