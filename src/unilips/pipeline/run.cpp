#include "unilips/pipeline/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/io/atomic_file.hpp"
#include "unilips/io/boxes_file.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/pipeline/metrics.hpp"
#include "unilips/pipeline/run_yaml.hpp"

namespace unilips::pipeline {
namespace fs = std::filesystem;
namespace {

// labels/<frame>.label (when there are semantics), mos/<frame>.label, map/refined.ply.
void writeFusionOutputs(const fs::path& tmp, const io::Sequence& seq, const mapping::StaticMap& map,
                        const FusionStageResult& f) {
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    const std::string name = seq.frameName(i) + ".label";
    if (f.has_semantics)
      io::writeLabels(tmp / "labels" / name,
                      std::vector<uint32_t>(f.labels[i].begin(), f.labels[i].end()));
    std::vector<uint32_t> mos(f.moving[i].size());
    for (std::size_t k = 0; k < mos.size(); ++k)
      mos[k] = f.moving[i][k] ? core::label::kMoving : core::label::kMosStatic;
    io::writeLabels(tmp / "mos" / name, mos);
  }
  std::vector<Eigen::Vector3f> xyz;
  io::PlyField label{"label", {}, {}}, probability{"static_probability", {}, {}};
  for (std::size_t m = 0; m < map.points.size(); ++m) {
    if (!f.in_refined[m]) continue;
    xyz.push_back(map.points[m]);
    label.u32.push_back(f.map_labels[m]);
    probability.f32.push_back(f.static_probability[m]);
  }
  io::writePly(
      tmp / "map" / "refined.ply", xyz,
      xyz.empty() ? std::vector<io::PlyField>{} : std::vector<io::PlyField>{label, probability});
}

// boxes/<frame>.txt in each scan's LiDAR frame, boxes/boxes.json in the world frame.
void writeBoxesOutputs(const fs::path& tmp, const io::Sequence& seq, const BoxesStageResult& b) {
  std::vector<std::string> names(seq.numFrames());
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    names[i] = seq.frameName(i);
    io::writeFrameBoxes(tmp / "boxes" / (names[i] + ".txt"), b.boxes_lidar[i]);
  }
  io::writeNuscenesJson(tmp / "boxes" / "boxes.json", names, b.boxes_world,
                        "unilips moving-object boxes (world frame of poses/refined.txt)");
}

std::string boxesLogLines(const BoxesStageResult& b) {
  if (!b.ran) return "boxes skipped (boxes.enabled: false)\n";
  return fmt::format(
      "boxes {:.2f} s (detection {:.2f}, tracking {:.2f}, splines {:.2f}): {} cuboids, {} "
      "tracks\n",
      b.detect_s + b.track_s + b.smooth_s, b.detect_s, b.track_s, b.smooth_s, b.detections,
      b.tracks.size());
}

std::string densifyLogLines(const DensifyStageResult& d) {
  if (!d.ran) return "densify skipped (densify.enabled: false)\n";
  return fmt::format("densify {:.2f} s: {} dense points from {} raw ({:.2f} x)\n", d.densify_s,
                     d.dense_points, d.raw_points, d.density_ratio_all);
}

std::string fusionLogLines(const FusionStageResult& f) {
  return fmt::format(
      "fusion {:.2f} s (accumulation {:.2f}, propagation {:.2f}, IWU {:.2f}, "
      "outputs {:.2f}): M_refined keeps {} map points\n",
      f.accumulate_s + f.propagate_s + f.iwu_s + f.outputs_s, f.accumulate_s, f.propagate_s,
      f.iwu_s, f.outputs_s, f.refined_points);
}

std::string imageLogLines(const ImageStageResult& r) {
  if (!r.ran) return "lifting skipped: no 2D label maps (labels2d.source)\n";
  return fmt::format(
      "lifting {:.2f} s from {}: {} points in a camera view, {} dropped as occluded, {} labelled"
      "{}\n",
      r.lifting_s, r.source, r.points_inside, r.points_occluded, r.points_labelled,
      r.frames_without_maps ? fmt::format(" ({} frames had no label map)", r.frames_without_maps)
                            : std::string());
}

}  // namespace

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
  // Label maps first: a bad model file or folder fails before the LiDAR branch runs.
  const auto label_source = makeLabelSource(config.image.labels, *seq);
  const fs::path tmp = io::partialPath(out);
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  // A run that fails leaves no half-written folder behind.
  struct RemoveOnFailure {
    const fs::path& dir;
    bool done = false;
    ~RemoveOnFailure() {
      std::error_code ec;
      if (!done) fs::remove_all(dir, ec);
    }
  } guard{tmp};

  LidarBranchResult lidar = runLidarBranch(*seq, config.lidar, progress, true);
  io::writeKittiPoses(tmp / "poses" / "odometry.txt", lidar.poses);
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    std::vector<uint32_t> words(lidar.moving[i].size());
    for (std::size_t k = 0; k < words.size(); ++k)
      words[k] = lidar.moving[i][k] ? core::label::kMoving : core::label::kMosStatic;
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
  const ImageStageResult lifted =
      runImageStage(*seq, lidar.deskewed, mapped.refined.T_world_scan, config.image,
                    label_source.get(), progress, tmp / "seg2d");
  if (lifted.ran)
    for (std::size_t i = 0; i < seq->numFrames(); ++i)
      io::writeLabels(tmp / "lifted" / (seq->frameName(i) + ".label"),
                      std::vector<uint32_t>(lifted.lifted[i].begin(), lifted.lifted[i].end()));
  const FusionStageResult fused =
      runFusion(*seq, lidar.deskewed, mapped.refined.T_world_scan, mapped.map, lifted,
                config.fusion, config.mapping, progress);
  writeFusionOutputs(tmp, *seq, mapped.map, fused);
  const BoxesStageResult boxed = runBoxes(*seq, lidar.deskewed, mapped.refined.T_world_scan,
                                          lifted.lifted, fused.moving, config.boxes, progress);
  if (boxed.ran) writeBoxesOutputs(tmp, *seq, boxed);
  const DensifyStageResult dense = runDensify(
      *seq, lidar.deskewed, mapped.refined.T_world_scan, mapped.map.points, fused.map_labels,
      fused.in_refined, fused.labels, fused.moving, boxed.tracks, config.densify, tmp, progress);
  Metrics metrics = lidarBranchMetrics(*seq, lidar);
  addMappingMetrics(*seq, mapped, metrics);
  addImageMetrics(lifted, metrics);
  addFusionMetrics(fused, metrics);
  addBoxesMetrics(boxed, metrics);
  addDensifyMetrics(dense, metrics);
  RunSummary summary;
  summary.frames = seq->numFrames();
  summary.metrics_json = metricsJson(metrics);
  io::writeTextAtomic(tmp / "metrics.json", summary.metrics_json);
  io::writeTextAtomic(
      tmp / "log.txt",
      fmt::format("input {} ({}, {} frames)\nodometry {:.2f} s ({} frames with the IMU prior)\n"
                  "mos_init {:.2f} s\nmapping {:.2f} s ({} keyframes, {} verified loops)\n"
                  "static map {:.2f} s ({} points)\n{}",
                  input.string(), seq->format(), seq->numFrames(), lidar.odometry_s,
                  lidar.frames_with_imu, lidar.mos_s, mapped.mapping_s,
                  mapped.refined.keyframes.size(), mapped.refined.loops.size(), mapped.map_s,
                  mapped.map.points.size(),
                  imageLogLines(lifted) + fusionLogLines(fused) + boxesLogLines(boxed) +
                      densifyLogLines(dense)));
  io::writeTextAtomic(tmp / "run.yaml", runYaml(input, config));
  if (fs::exists(out)) fs::remove_all(out);
  fs::rename(tmp, out);
  guard.done = true;
  return summary;
}

}  // namespace unilips::pipeline
