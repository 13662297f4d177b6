#include "unilips/outputs/densify/dense_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

namespace unilips::densify {
namespace {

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
  // Raw and object points occlude; every point takes part in r_min, and the mask of the raw
  // points is ignored (real returns are always kept). The object points kept go straight after
  // the raw ones.
  std::vector<Eigen::Vector3f>& occluders = work.occluders;
  std::vector<uint16_t>& object_labels = work.object_labels;
  std::size_t n_objects = 0;
  for (const PlacedObject& o : objects) {
    n_objects += o.points_object.size();
    for (const auto& part : o.points_shared) n_objects += part.size();
  }
  occluders.clear(), object_labels.clear();
  reserveFor(occluders, n_raw + n_objects);
  occluders.insert(occluders.end(), raw_points.begin(), raw_points.end());
  const double r2 = config.max_range_m * config.max_range_m;
  // The object points in range, a chunk at a time, binned together for the free-space test
  // (the bins of RawScanBins::seenThrough, found by the vectorised BinGrid::binsOf).
  const detail::BinGrid grid(config.culling);
  constexpr std::size_t kChunk = 256;
  alignas(32) float qx[kChunk], qy[kChunk], qz[kChunk];
  alignas(32) uint32_t bins[kChunk];
  for (const PlacedObject& o : objects) {
    const auto place = [&](std::span<const Eigen::Vector3f> points) {
      for (std::size_t k0 = 0; k0 < points.size(); k0 += kChunk) {
        std::size_t m = 0;
        for (std::size_t k = k0; k < std::min(points.size(), k0 + kChunk); ++k) {
          const Eigen::Vector3d q = o.T_sensor_object * points[k].cast<double>();
          if (!(q.squaredNorm() <= r2)) continue;
          const Eigen::Vector3f f = q.cast<float>();
          qx[m] = f.x(), qy[m] = f.y(), qz[m] = f.z(), ++m;
        }
        if (free_space) grid.binsOf(qx, qy, qz, m, bins);
        for (std::size_t i = 0; i < m; ++i) {
          const Eigen::Vector3f q(qx[i], qy[i], qz[i]);
          if (free_space && free_space->seenThroughInBin(bins[i], q.norm())) continue;
          occluders.push_back(q);
          object_labels.push_back(o.label);
        }
      }
    };
    place(o.points_object);
    for (const auto& part : o.points_shared) place(part);
  }
  const RawScanBins* seen = free_space ? &*free_space : nullptr;

  // The raw points, then the visible map points (gathered straight into out), then the visible
  // object points.
  out.points.clear(), out.intensity.clear(), out.labels.clear(), out.source.clear();
  out.points.assign(raw_points.begin(), raw_points.end());
  if (!config.points_only) {
    if (raw_labels.empty())
      out.labels.assign(n_raw, 0);
    else
      out.labels.assign(raw_labels.begin(), raw_labels.end());
  }
  std::vector<uint16_t>* map_labels = config.points_only ? nullptr : &out.labels;
  std::vector<uint8_t>& occluder_visible = work.occluder_visible;
  if (config.skip_hidden_blocks) {
    map.gatherVisible(T_world_lidar, config.max_range_m, occluders, config.culling, seen,
                      out.points, map_labels, occluder_visible);
  } else {
    CulledCrop& culled = work.culled;
    culled =
        cullCrop(map.gather(T_world_lidar, config.max_range_m), occluders, config.culling, seen);
    const auto& m = culled.map;
    out.points.insert(out.points.end(), m.points_sensor.begin(), m.points_sensor.end());
    if (map_labels) map_labels->insert(map_labels->end(), m.labels.begin(), m.labels.end());
    occluder_visible.assign(culled.occluder_visible.begin(), culled.occluder_visible.end());
  }
  const std::size_t n_map = out.points.size() - n_raw;
  if (!config.points_only) {
    const std::size_t kept =
        out.points.size() + static_cast<std::size_t>(std::count(occluder_visible.begin() + n_raw,
                                                                occluder_visible.end(), 1));
    reserveFor(out.intensity, kept);
    reserveFor(out.source, kept);
    if (raw_intensity.empty())
      out.intensity.assign(n_raw, 0.f);
    else
      out.intensity.assign(raw_intensity.begin(), raw_intensity.end());
    out.intensity.resize(n_raw + n_map, 0.f);
    out.source.assign(n_raw, static_cast<uint8_t>(PointSource::raw));
    out.source.resize(n_raw + n_map, static_cast<uint8_t>(PointSource::map));
  }
  for (std::size_t i = 0; i < object_labels.size(); ++i) {
    if (!occluder_visible[n_raw + i]) continue;
    out.points.push_back(occluders[n_raw + i]);
    if (config.points_only) continue;
    out.intensity.push_back(0.f);
    out.labels.push_back(object_labels[i]);
    out.source.push_back(static_cast<uint8_t>(PointSource::object));
  }
}

}  // namespace unilips::densify
