#include "unilips/outputs/boxes/detect.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "unilips/core/labels.hpp"

namespace unilips::boxes {
namespace {

// The window's moving points in the centre scan's frame, with their labels and whether they
// come from the centre scan.
struct Aggregate {
  std::vector<Eigen::Vector3f> points;
  std::vector<uint16_t> labels;
  std::vector<char> from_centre;
};

Aggregate aggregateWindow(const std::vector<MovingScan>& scans, std::size_t centre,
                          std::size_t first, std::size_t last) {
  Aggregate a;
  std::size_t total = 0;
  for (std::size_t k = first; k <= last; ++k) total += scans[k].points_sensor.size();
  a.points.reserve(total), a.labels.reserve(total), a.from_centre.reserve(total);
  const Eigen::Isometry3d T_centre_world = scans[centre].T_world_lidar.inverse();
  for (std::size_t k = first; k <= last; ++k) {
    const Eigen::Isometry3f T = (T_centre_world * scans[k].T_world_lidar).cast<float>();
    for (const auto& p : scans[k].points_sensor) a.points.push_back(T * p);
    a.labels.insert(a.labels.end(), scans[k].labels.begin(), scans[k].labels.end());
    a.from_centre.insert(a.from_centre.end(), scans[k].points_sensor.size(), k == centre);
  }
  return a;
}

// One point per voxel: the first in input order. Returns the kept points' indices (ascending)
// and, per input point, the position of its voxel's kept point among them. Sorting packed voxel
// keys keeps this fast and independent of hashing.
struct Downsampled {
  std::vector<std::size_t> kept;
  std::vector<uint32_t> voxel_of;
};

Downsampled voxelDownsample(const std::vector<Eigen::Vector3f>& points, double voxel_m) {
  constexpr int64_t kHalfRange = 1 << 20;  // 21 bits per axis: +-1e6 voxels
  const auto inv = static_cast<float>(1.0 / voxel_m);
  std::vector<std::pair<uint64_t, uint32_t>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    uint64_t key = 0;
    for (int d = 0; d < 3; ++d) {
      const auto c = static_cast<int64_t>(std::floor(points[i][d] * inv));
      key = (key << 21) |
            static_cast<uint64_t>(std::clamp<int64_t>(c + kHalfRange, 0, 2 * kHalfRange - 1));
    }
    keyed[i] = {key, static_cast<uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  Downsampled d;
  d.voxel_of.resize(points.size());
  std::vector<uint32_t> first_of(points.size());  // per input point: its voxel's first point
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    const bool new_voxel = i == 0 || keyed[i].first != keyed[i - 1].first;
    first_of[keyed[i].second] = new_voxel ? keyed[i].second : first_of[keyed[i - 1].second];
  }
  std::vector<uint32_t> position(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (first_of[i] == i) position[i] = static_cast<uint32_t>(d.kept.size()), d.kept.push_back(i);
    d.voxel_of[i] = position[first_of[i]];
  }
  return d;
}

// Static class of a moving point's label for the class vote; 0 when it is not movable.
uint16_t votingClass(uint16_t label) {
  const uint16_t s = core::toStatic(label);
  if (s == core::label::kBicycle) return core::label::kBicyclist;
  if (s == core::label::kMotorcycle) return core::label::kMotorcyclist;
  return core::isMovable(s) ? s : 0;
}

struct Cluster {
  std::vector<Eigen::Vector3f> all, centre;
  std::array<int, core::label::kMotorcyclist + 1> votes{};
  int static_votes = 0;  // points labelled with a class that does not move (road, building...)
  bool staticBySemantics() const {
    int movable = 0;
    for (const int v : votes) movable += v;
    return static_votes > movable;
  }
  uint16_t label() const {
    const auto best = std::max_element(votes.begin() + 1, votes.end());  // first max: smaller id
    return *best > 0 ? static_cast<uint16_t>(best - votes.begin()) : 0;
  }
};

// Ours (the paper takes every class from the semantics): a cluster none of whose points carries
// a movable label -- out of every camera's view -- is classed by its fitted size (m), before the
// minimum size is applied.
uint16_t classFromShape(const core::Box3& box) {
  const double l = box.size_lwh.x(), w = box.size_lwh.y(), h = box.size_lwh.z();
  if (l > 6.0 || h > 2.6) return core::label::kTruck;
  if (l <= 1.2 && w <= 1.0 && h >= 1.0) return core::label::kPerson;
  if (l <= 2.3 && w <= 1.0 && h >= 1.0) return core::label::kBicyclist;
  return core::label::kCar;
}

void checkInputs(const std::vector<MovingScan>& scans, std::size_t centre,
                 const DetectConfig& config) {
  if (centre >= scans.size()) throw std::invalid_argument("detectBoxes: centre out of range");
  if (config.window_scans < 1 || config.window_scans % 2 == 0 || !(config.voxel_m > 0) ||
      config.min_points < 0 || !(config.score_half_points > 0))
    throw std::invalid_argument(
        "detectBoxes: needs an odd window_scans >= 1, voxel_m > 0, min_points >= 0 and "
        "score_half_points > 0");
}

}  // namespace

std::vector<core::Box3> detectBoxes(const std::vector<MovingScan>& scans, std::size_t centre,
                                    const DetectConfig& config) {
  checkInputs(scans, centre, config);
  const auto half = static_cast<std::size_t>(config.window_scans / 2);
  const std::size_t first = centre >= half ? centre - half : 0;
  const std::size_t last = std::min(scans.size() - 1, centre + half);
  for (std::size_t k = first; k <= last; ++k)
    if (scans[k].labels.size() != scans[k].points_sensor.size())
      throw std::invalid_argument("detectBoxes: labels and points differ in number");

  const Aggregate window = aggregateWindow(scans, centre, first, last);
  const Downsampled voxels = voxelDownsample(window.points, config.voxel_m);
  std::vector<Eigen::Vector3f> voxel_points(voxels.kept.size());
  for (std::size_t i = 0; i < voxels.kept.size(); ++i)
    voxel_points[i] = window.points[voxels.kept[i]];
  // Clusters over all voxels, and with the far settings over the voxels beyond far_range_m
  // (less a 5 m overlap); a cluster is kept from the pass its centroid's range belongs to.
  std::vector<std::vector<int>> passes = {hdbscan(voxel_points, config.hdbscan)};
  std::vector<int> far_voxel;  // indices into voxel_points of the far pass
  const bool far = config.far_range_m > 0;
  if (far) {
    std::vector<Eigen::Vector3f> far_points;
    for (std::size_t v = 0; v < voxel_points.size(); ++v)
      if (voxel_points[v].head<2>().norm() >= config.far_range_m - 5.0) {
        far_points.push_back(voxel_points[v]);
        far_voxel.push_back(static_cast<int>(v));
      }
    HdbscanConfig h = config.hdbscan;
    h.min_cluster_size = config.far_min_cluster_size;
    h.min_samples = config.far_min_samples;
    const std::vector<int> far_labels = hdbscan(far_points, h);
    std::vector<int> per_voxel(voxel_points.size(), -1);
    for (std::size_t k = 0; k < far_voxel.size(); ++k) per_voxel[far_voxel[k]] = far_labels[k];
    passes.push_back(std::move(per_voxel));
  }
  std::vector<Cluster> clusters;
  for (std::size_t pass = 0; pass < passes.size(); ++pass) {
    const std::vector<int>& voxel_cluster = passes[pass];
    const int num_clusters =
        voxel_cluster.empty() ? 0
                              : 1 + *std::max_element(voxel_cluster.begin(), voxel_cluster.end());
    std::vector<Cluster> found(static_cast<std::size_t>(std::max(0, num_clusters)));
    for (std::size_t i = 0; i < window.points.size(); ++i) {
      const int c = voxel_cluster[voxels.voxel_of[i]];
      if (c < 0) continue;
      Cluster& cl = found[static_cast<std::size_t>(c)];
      cl.all.push_back(window.points[i]);
      if (window.from_centre[i]) cl.centre.push_back(window.points[i]);
      const uint16_t v = votingClass(window.labels[i]);
      if (v > 0 && v < cl.votes.size()) ++cl.votes[v];
      if (v == 0 && window.labels[i] != core::label::kUnlabeled) ++cl.static_votes;
    }
    for (Cluster& cl : found) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : cl.all) mean += p.cast<double>();
      const double range = cl.all.empty() ? 0 : (mean / cl.all.size()).head<2>().norm();
      const bool far_cluster = far && range >= config.far_range_m;
      if (far_cluster == (pass == 1)) clusters.push_back(std::move(cl));
    }
  }

  std::vector<core::Box3> boxes;
  boxes.reserve(clusters.size());
  for (const Cluster& cl : clusters) {
    if (config.drop_static_clusters && cl.staticBySemantics()) continue;
    const bool on_centre = config.fit_on_current_scan &&
                           cl.centre.size() >= static_cast<std::size_t>(config.min_points);
    core::Box3 box = fitCuboid(on_centre ? cl.centre : cl.all, config.cuboid);
    box.label = cl.label();
    if (box.label == 0) box.label = classFromShape(box);
    enforceMinimumSize(box, Eigen::Vector3d::Zero(), minimumSizeFor(box.label));
    const auto n = static_cast<double>(cl.all.size());
    box.score = n / (n + config.score_half_points);
    box.num_points = static_cast<int>(cl.centre.size());
    box.moving = true;
    box.track_id = -1;
    box.velocity_xy.setZero();
    boxes.push_back(box);
  }
  return boxes;
}

}  // namespace unilips::boxes
