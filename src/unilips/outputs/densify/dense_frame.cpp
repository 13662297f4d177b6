#include "unilips/outputs/densify/dense_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

namespace unilips::densify {
namespace {

// Appends the points of `src` flagged in mask[offset + i] to `out` with the given source.
void appendVisible(const std::vector<Eigen::Vector3f>& src, const std::vector<uint16_t>& labels,
                   const std::vector<uint8_t>& mask, std::size_t offset, PointSource source,
                   DenseFrame& out) {
  for (std::size_t i = 0; i < src.size(); ++i) {
    if (!mask[offset + i]) continue;
    out.points.push_back(src[i]);
    out.intensity.push_back(0.f);
    out.labels.push_back(labels[i]);
    out.source.push_back(static_cast<uint8_t>(source));
  }
}

// Reserves room for n elements with an eighth to spare when it must grow: the frames of a drive
// grow by a little, frame after frame, and an exact reservation would move the buffer each time.
template <typename T>
void reserveFor(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 8);
}

}  // namespace

DenseFrame densifyFrame(const StaticMapTiles& map, const Eigen::Isometry3d& T_world_lidar,
                        const std::vector<Eigen::Vector3f>& raw_points,
                        const std::vector<float>& raw_intensity,
                        const std::vector<uint16_t>& raw_labels,
                        const std::vector<PlacedObject>& objects, const DenseFrameConfig& config) {
  DenseFrameWorkspace work;
  DenseFrame out;
  densifyFrame(map, T_world_lidar, raw_points, raw_intensity, raw_labels, objects, config, work,
               out);
  return out;
}

void densifyFrame(const StaticMapTiles& map, const Eigen::Isometry3d& T_world_lidar,
                  const std::vector<Eigen::Vector3f>& raw_points,
                  const std::vector<float>& raw_intensity, const std::vector<uint16_t>& raw_labels,
                  const std::vector<PlacedObject>& objects, const DenseFrameConfig& config,
                  DenseFrameWorkspace& work, DenseFrame& out) {
  const std::size_t n_raw = raw_points.size();
  if ((!raw_intensity.empty() && raw_intensity.size() != n_raw) ||
      (!raw_labels.empty() && raw_labels.size() != n_raw))
    throw std::invalid_argument("densifyFrame: one intensity and label per raw point expected");

  std::optional<RawScanBins>& free_space = work.free_space;
  if (!config.seen_through.enabled)
    free_space.reset();
  else if (free_space && free_space->builtWith(config.seen_through, config.culling))
    free_space->reset(raw_points);
  else
    free_space.emplace(raw_points, config.seen_through, config.culling);
  std::vector<Eigen::Vector3f>& object_points = work.object_points;
  std::vector<uint16_t>& object_labels = work.object_labels;
  object_points.clear(), object_labels.clear();
  const double r2 = config.max_range_m * config.max_range_m;
  for (const PlacedObject& o : objects) {
    for (const Eigen::Vector3f& p : o.points_object) {
      const Eigen::Vector3d q = o.T_sensor_object * p.cast<double>();
      if (!(q.squaredNorm() <= r2)) continue;
      if (free_space && free_space->seenThrough(q.cast<float>())) continue;
      object_points.push_back(q.cast<float>());
      object_labels.push_back(o.label);
    }
  }
  // Raw and object points occlude; every point takes part in r_min, and the mask of the raw
  // points is ignored (real returns are always kept).
  std::vector<Eigen::Vector3f>& occluders = work.occluders;
  occluders.clear();
  reserveFor(occluders, n_raw + object_points.size());
  occluders.insert(occluders.end(), raw_points.begin(), raw_points.end());
  occluders.insert(occluders.end(), object_points.begin(), object_points.end());
  const RawScanBins* seen = free_space ? &*free_space : nullptr;
  CulledCrop& culled = work.culled;
  if (config.skip_hidden_blocks)
    map.gatherVisible(T_world_lidar, config.max_range_m, occluders, config.culling, seen, culled);
  else
    culled =
        cullCrop(map.gather(T_world_lidar, config.max_range_m), occluders, config.culling, seen);

  const std::size_t kept =
      n_raw + culled.map.points_sensor.size() +
      static_cast<std::size_t>(
          std::count(culled.occluder_visible.begin() + n_raw, culled.occluder_visible.end(), 1));
  out.points.clear(), out.intensity.clear(), out.labels.clear(), out.source.clear();
  const auto& m = culled.map;
  if (config.points_only) {
    reserveFor(out.points, kept);
    out.points.assign(raw_points.begin(), raw_points.end());
    out.points.insert(out.points.end(), m.points_sensor.begin(), m.points_sensor.end());
    for (std::size_t i = 0; i < object_points.size(); ++i)
      if (culled.occluder_visible[n_raw + i]) out.points.push_back(object_points[i]);
    return;
  }
  reserveFor(out.points, kept);
  reserveFor(out.intensity, kept);
  reserveFor(out.labels, kept);
  reserveFor(out.source, kept);
  out.points.assign(raw_points.begin(), raw_points.end());
  if (raw_intensity.empty())
    out.intensity.assign(n_raw, 0.f);
  else
    out.intensity.assign(raw_intensity.begin(), raw_intensity.end());
  if (raw_labels.empty())
    out.labels.assign(n_raw, 0);
  else
    out.labels.assign(raw_labels.begin(), raw_labels.end());
  out.source.assign(n_raw, static_cast<uint8_t>(PointSource::raw));
  out.points.insert(out.points.end(), m.points_sensor.begin(), m.points_sensor.end());
  out.intensity.resize(out.intensity.size() + m.points_sensor.size(), 0.f);
  out.labels.insert(out.labels.end(), m.labels.begin(), m.labels.end());
  out.source.resize(out.source.size() + m.points_sensor.size(),
                    static_cast<uint8_t>(PointSource::map));
  appendVisible(object_points, object_labels, culled.occluder_visible, n_raw, PointSource::object,
                out);
}

}  // namespace unilips::densify
