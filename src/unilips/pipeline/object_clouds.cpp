#include "unilips/pipeline/object_clouds.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <span>

#include "unilips/core/se3.hpp"
#include "unilips/core/voxel_hash_map.hpp"

namespace unilips::pipeline {
namespace {

Eigen::Isometry3d boxPose(const core::Box3& b) {
  return core::fromRollPitchYaw(0, 0, b.yaw, b.centre);
}

}  // namespace

ObjectCloud thinObjectCloud(const ObjectCloud& cloud, double voxel_m) {
  const std::vector<std::size_t> kept = core::firstInVoxel(cloud.points, voxel_m);
  ObjectCloud out;
  out.points.reserve(kept.size());
  std::size_t run = 0;  // the run of the point taken last
  for (std::size_t k : kept) {
    while (run + 1 < cloud.runs.size() && cloud.runs[run + 1].second <= k) ++run;
    if (out.runs.empty() || out.runs.back().first != cloud.runs[run].first)
      out.runs.emplace_back(cloud.runs[run].first, out.points.size());
    out.points.push_back(cloud.points[k]);
  }
  return out;
}

std::vector<ObjectCloud> objectClouds(const core::ScanSource& scans,
                                      const std::vector<Eigen::Isometry3d>& poses,
                                      const ScanValues<uint8_t>& moving,
                                      const std::vector<boxes::Track>& tracks, double margin_m,
                                      double voxel_m) {
  // The measured states of every frame, so each scan's moving points are read once.
  std::vector<std::vector<std::pair<std::size_t, const boxes::TrackState*>>> at(scans.size());
  for (std::size_t t = 0; t < tracks.size(); ++t)
    for (const boxes::TrackState& s : tracks[t].states)
      if (s.measured && s.frame >= 0 && static_cast<std::size_t>(s.frame) < scans.size())
        at[static_cast<std::size_t>(s.frame)].emplace_back(t, &s);
  std::vector<ObjectCloud> out(tracks.size());
  // Frames in parallel, a batch at a time (each state's points inside its box kept until then),
  // then appended to their clouds in frame order.
  constexpr std::size_t kBatch = 64;
  std::vector<std::vector<std::vector<Eigen::Vector3f>>> inside(kBatch);  // [frame][state]
  for (std::size_t f0 = 0; f0 < at.size(); f0 += kBatch) {
    const std::size_t f1 = std::min(at.size(), f0 + kBatch);
    tbb::parallel_for(f0, f1, [&](std::size_t f) {
      std::vector<std::vector<Eigen::Vector3f>>& in_box = inside[f - f0];
      in_box.assign(at[f].size(), {});
      if (at[f].empty()) return;
      std::vector<Eigen::Vector3f> movers;
      {
        const auto scan = scans.scan(f);
        const std::vector<uint8_t> scan_moving = moving.get(f);
        for (std::size_t k = 0; k < scan->size() && k < scan_moving.size(); ++k)
          if (scan_moving[k]) movers.push_back((*scan)[k]);
      }
      for (std::size_t j = 0; j < at[f].size(); ++j) {
        const boxes::TrackState* s = at[f][j].second;
        const Eigen::Isometry3f T_box_lidar = (boxPose(s->box).inverse() * poses[f]).cast<float>();
        const Eigen::Vector3f half = (s->box.size_lwh / 2.0).cast<float>() +
                                     Eigen::Vector3f::Constant(static_cast<float>(margin_m));
        for (const Eigen::Vector3f& q : movers) {
          const Eigen::Vector3f p = T_box_lidar * q;
          if ((p.cwiseAbs() - half).maxCoeff() > 0) continue;
          in_box[j].push_back(p);
        }
      }
    });
    for (std::size_t f = f0; f < f1; ++f)
      for (std::size_t j = 0; j < at[f].size(); ++j) {
        const std::vector<Eigen::Vector3f>& points = inside[f - f0][j];
        if (points.empty()) continue;
        ObjectCloud& cloud = out[at[f][j].first];
        cloud.runs.emplace_back(at[f][j].second->frame, cloud.points.size());
        cloud.points.insert(cloud.points.end(), points.begin(), points.end());
      }
  }
  if (voxel_m > 0)
    tbb::parallel_for(std::size_t{0}, out.size(),
                      [&](std::size_t t) { out[t] = thinObjectCloud(out[t], voxel_m); });
  return out;
}

std::vector<densify::PlacedObject> placedObjects(const std::vector<boxes::Track>& tracks,
                                                 const std::vector<ObjectCloud>& clouds,
                                                 const Eigen::Isometry3d& T_world_lidar, int i) {
  std::vector<densify::PlacedObject> out;
  const Eigen::Isometry3d T_lidar_world = T_world_lidar.inverse();
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    const auto& states = tracks[t].states;
    const auto it = std::find_if(states.begin(), states.end(),
                                 [i](const boxes::TrackState& s) { return s.frame == i; });
    if (it == states.end()) continue;
    densify::PlacedObject o;
    o.label = tracks[t].label;
    o.T_sensor_object = T_lidar_world * boxPose(it->box);
    const std::span<const Eigen::Vector3f> all(clouds[t].points);
    const auto& runs = clouds[t].runs;
    const auto own =
        std::find_if(runs.begin(), runs.end(),
                     [i](const std::pair<int, std::size_t>& r) { return r.first == i; });
    if (own == runs.end()) {
      if (!all.empty()) o.points_shared.push_back(all);
    } else {  // all but frame i's run
      const std::size_t end = own + 1 == runs.end() ? all.size() : (own + 1)->second;
      if (own->second > 0) o.points_shared.push_back(all.subspan(0, own->second));
      if (end < all.size()) o.points_shared.push_back(all.subspan(end));
    }
    if (!o.points_shared.empty()) out.push_back(std::move(o));
  }
  return out;
}

}  // namespace unilips::pipeline
