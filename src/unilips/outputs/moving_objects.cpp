#include "unilips/outputs/moving_objects.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "unilips/core/kdtree.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/core/map_index.hpp"

namespace unilips::outputs {
namespace {

// The flagged points and their indices; with finite_only, only those that are finite (one that
// is not has no neighbours, and the grids refuse it).
struct Subset {
  std::vector<std::size_t> index;
  std::vector<Eigen::Vector3f> points;
};

Subset subset(const std::vector<Eigen::Vector3f>& points, const std::vector<uint8_t>& flags,
              bool finite_only) {
  Subset s;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (flags[k] && (!finite_only || points[k].allFinite()))
      s.index.push_back(k), s.points.push_back(points[k]);
  return s;
}

// Grid cell for neighbour counts within r, m: the radius itself (27 cells to look at).
float cellFor(float r) {
  return std::max(r, 0.05f);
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
  std::vector<uint8_t> moving(scan_sensor.size(), 0);
  const auto r = static_cast<float>(config.neighbour_radius_m);
  // "At least n others": n + 1 candidates within the radius, the candidate itself included,
  // counted on a grid of the radius (a dense cluster stops at its own cell).
  const auto k = static_cast<std::size_t>(std::max(0, config.min_neighbours)) + 1;
  const Subset c = subset(scan_sensor, candidate, true);
  if (c.index.empty()) return moving;
  const core::MapIndex grid(c.points, cellFor(r));
  for (std::size_t j = 0; j < c.index.size(); ++j)
    moving[c.index[j]] = grid.countWithin(c.points[j], r, k) >= k;
  return moving;
}

void labelMovingPoints(const std::vector<Eigen::Vector3f>& scan_sensor,
                       const std::vector<uint8_t>& moving, std::vector<uint16_t>& labels,
                       const MovingObjectsConfig& config) {
  if (moving.size() != scan_sensor.size() || labels.size() != scan_sensor.size())
    throw std::invalid_argument("labelMovingPoints: sizes differ");
  const Subset m = subset(scan_sensor, moving, false);
  const auto r = static_cast<float>(config.neighbour_radius_m);
  std::vector<uint16_t> own(m.index.size());
  std::vector<uint8_t> movable(m.index.size());
  for (std::size_t j = 0; j < m.index.size(); ++j) {
    own[j] = core::toStatic(labels[m.index[j]]);
    movable[j] = core::isMovable(own[j]);
  }
  // Only a point with a movable-labelled moving point within the radius can get a vote; the
  // others are moving-car without a k-NN search (every one of them, in a log without
  // semantics). The tree over the moving points is built only when some point needs it.
  const Subset voters = subset(m.points, movable, true);
  std::optional<core::MapIndex> voter_grid;
  if (!voters.index.empty()) voter_grid.emplace(voters.points, cellFor(r));
  std::optional<core::KdTree> tree;
  std::vector<uint16_t> out(m.index.size());
  for (std::size_t j = 0; j < m.index.size(); ++j) {
    if (movable[j]) {
      out[j] = movingTwin(own[j]);
      continue;
    }
    out[j] = movingTwin(core::label::kCar);
    if (!voter_grid || voter_grid->countWithin(m.points[j], r, 1) == 0) continue;
    if (!tree) tree.emplace(m.points);
    // Votes per movable label, in order of first vote (at most kVoters labels).
    std::pair<uint16_t, int> votes[kVoters];
    std::size_t labels_voting = 0;
    for (const auto& nb : tree->knn(m.points[j], kVoters)) {
      if (nb.distance_sq > r * r) break;
      if (!movable[nb.index]) continue;
      std::size_t v = 0;
      while (v < labels_voting && votes[v].first != own[nb.index]) ++v;
      if (v == labels_voting) votes[labels_voting++] = {own[nb.index], 0};
      ++votes[v].second;
    }
    // The most votes; ties go to the smaller id.
    uint16_t best = core::label::kCar;
    int best_votes = 0;
    for (std::size_t v = 0; v < labels_voting; ++v)
      if (votes[v].second > best_votes || (votes[v].second == best_votes && votes[v].first < best))
        best = votes[v].first, best_votes = votes[v].second;
    out[j] = movingTwin(best);
  }
  for (std::size_t j = 0; j < m.index.size(); ++j) labels[m.index[j]] = out[j];
}

}  // namespace unilips::outputs
