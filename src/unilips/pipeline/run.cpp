#include "unilips/pipeline/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/io/atomic_file.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/pipeline/metrics.hpp"

namespace unilips::pipeline {
namespace fs = std::filesystem;

RunSummary runPipeline(const fs::path& input, const fs::path& out_arg, const RunConfig& config,
                       const Progress& progress) {
  const fs::path out = io::folderPath(out_arg);
  if (fs::exists(out) && !config.overwrite)
    throw std::runtime_error(out.string() + ": already exists (pass --overwrite to replace it)");
  if (fs::exists(out) && !fs::exists(out / "run.yaml") && !fs::is_empty(out))
    throw std::runtime_error(out.string() +
                             ": exists and is not a unilips run; refusing to replace it");
  const auto seq = io::openSequence(input);
  if (seq->numFrames() == 0) throw std::runtime_error(input.string() + ": no LiDAR frames");
  const fs::path tmp = io::partialPath(out);
  fs::remove_all(tmp);
  fs::create_directories(tmp);

  LidarBranchResult lidar = runLidarBranch(*seq, config.lidar, progress, true);
  io::writeKittiPoses(tmp / "poses" / "odometry.txt", lidar.poses);
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    std::vector<uint32_t> words(lidar.moving[i].size());
    for (std::size_t k = 0; k < words.size(); ++k)
      words[k] = lidar.moving[i][k] ? core::label::kMoving : 9;  // SemanticKITTI-MOS: 9 static
    io::writeLabels(tmp / "mos_init" / (seq->frameName(i) + ".label"), words);
  }
  if (progress) progress("mapping", 0, 1);
  MappingStageConfig mapping_config = config.mapping;
  mapping_config.use_imu = mapping_config.use_imu && config.lidar.use_imu;
  const MappingStageResult mapped =
      runMapping(*seq, lidar.deskewed, lidar.moving, lidar.poses, mapping_config);
  if (progress) progress("mapping", 1, 1);
  io::writeKittiPoses(tmp / "poses" / "refined.txt", mapped.refined.T_world_scan);
  std::vector<uint32_t> observations(mapped.map.points.size());
  for (std::size_t k = 0; k < observations.size(); ++k)
    observations[k] = static_cast<uint32_t>(mapped.map.observed_by[k].size());
  io::writePly(tmp / "map" / "static.ply", mapped.map.points,
               {io::PlyField{"observations", {}, observations}});
  Metrics metrics = lidarBranchMetrics(*seq, lidar);
  addMappingMetrics(*seq, mapped, metrics);
  RunSummary summary;
  summary.frames = seq->numFrames();
  summary.metrics_json = metricsJson(metrics);
  io::writeTextAtomic(tmp / "metrics.json", summary.metrics_json);
  io::writeTextAtomic(
      tmp / "log.txt",
      fmt::format("input {} ({}, {} frames)\nodometry {:.2f} s ({} frames with the IMU prior)\n"
                  "mos_init {:.2f} s\nmapping {:.2f} s ({} keyframes, {} verified loops)\n"
                  "static map {:.2f} s ({} points)\n",
                  input.string(), seq->format(), seq->numFrames(), lidar.odometry_s,
                  lidar.frames_with_imu, lidar.mos_s, mapped.mapping_s,
                  mapped.refined.keyframes.size(), mapped.refined.loops.size(), mapped.map_s,
                  mapped.map.points.size()));
  const auto& o = config.lidar.odometry;
  const auto& m = config.lidar.mos;
  io::writeTextAtomic(
      tmp / "run.yaml",
      fmt::format("# unilips run: resolved configuration\nversion: 0.1.0\ninput: {}\n"
                  "odometry:\n  max_range_m: {}\n  min_range_m: {}\n  voxel_m: {}\n"
                  "  ground_as_plane: {}\n  use_imu: {}\nmos:\n  window: {}\n"
                  "  free_space_margin_m: {}\n  min_conflicts: {}\n",
                  fs::absolute(input).string(), o.max_range_m, o.min_range_m, o.voxel_m,
                  o.ground_as_plane, config.lidar.use_imu, m.window, m.free_space_margin_m,
                  m.min_conflicts));
  if (fs::exists(out)) fs::remove_all(out);
  fs::rename(tmp, out);
  return summary;
}

}  // namespace unilips::pipeline
