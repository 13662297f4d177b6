#include "unilips/pipeline/run_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/io/boxes_file.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/io/poses_file.hpp"

namespace unilips::pipeline {
namespace fs = std::filesystem;
namespace {

std::vector<uint32_t> mosWords(const std::vector<uint8_t>& moving) {
  std::vector<uint32_t> words(moving.size());
  for (std::size_t k = 0; k < words.size(); ++k)
    words[k] = moving[k] ? core::label::kMoving : core::label::kMosStatic;
  return words;
}

}  // namespace

void writeLidarOutputs(const fs::path& dir, const io::Sequence& seq, const LidarBranchResult& r) {
  io::writeKittiPoses(dir / "poses" / "odometry.txt", r.poses);
  for (std::size_t i = 0; i < seq.numFrames(); ++i)
    io::writeLabels(dir / "mos_init" / (seq.frameName(i) + ".label"), mosWords(r.moving[i]));
}

void writeMappingOutputs(const fs::path& dir, const MappingStageResult& r) {
  io::writeKittiPoses(dir / "poses" / "refined.txt", r.refined.T_world_scan);
  // Written from the map's own arrays (a PlyField would copy the counts: 33 MB at 8 M points).
  const auto& points = r.map.points;
  const auto& observations = r.map.observations;
  if (observations.size() != points.size())
    throw std::logic_error("writeMappingOutputs: one observation count per map point expected");
  io::writePlyRows(dir / "map" / "static.ply", points.size(), {{"observations", false}},
                   [&](std::size_t i, uint32_t* v) {
                     std::memcpy(v, points[i].data(), 12);
                     v[3] = observations[i];
                   });
}

void writeImageOutputs(const fs::path& dir, const io::Sequence& seq, const ImageStageResult& r) {
  if (!r.ran) return;
  for (std::size_t i = 0; i < seq.numFrames(); ++i)
    io::writeLabels(dir / "lifted" / (seq.frameName(i) + ".label"), [&] {
      const std::vector<uint16_t> lifted = r.lifted.get(i);
      return std::vector<uint32_t>(lifted.begin(), lifted.end());
    }());
}

void writeFusionOutputs(const fs::path& dir, const io::Sequence& seq, const mapping::StaticMap& map,
                        const FusionStageResult& f) {
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    const std::string name = seq.frameName(i) + ".label";
    if (f.has_semantics) {
      const std::vector<uint16_t> labels = f.labels.get(i);
      io::writeLabels(dir / "labels" / name, std::vector<uint32_t>(labels.begin(), labels.end()));
    }
    io::writeLabels(dir / "mos" / name, mosWords(f.moving.get(i)));
  }
  // M_refined written straight from M's arrays, point by point: copies of its points, labels and
  // probabilities (159 MB at 8 M points) would sit in memory beside the boxes stage, which runs
  // while this writes.
  const auto refined = static_cast<std::size_t>(
      std::count_if(f.in_refined.begin(), f.in_refined.end(), [](uint8_t k) { return k != 0; }));
  if (f.in_refined.size() != map.points.size() || f.map_labels.size() != map.points.size() ||
      f.static_probability.size() != map.points.size())
    throw std::logic_error("writeFusionOutputs: one flag, label and probability per map point");
  std::size_t m = 0;  // the map point of the next vertex
  io::writePlyRows(
      dir / "map" / "refined.ply", refined,
      refined == 0 ? std::vector<io::PlyProperty>{}
                   : std::vector<io::PlyProperty>{{"label", false}, {"static_probability", true}},
      [&](std::size_t, uint32_t* v) {
        while (!f.in_refined[m]) ++m;
        std::memcpy(v, map.points[m].data(), 12);
        v[3] = f.map_labels[m];
        v[4] = std::bit_cast<uint32_t>(f.static_probability[m]);
        ++m;
      });
}

void writeBoxesOutputs(const fs::path& dir, const io::Sequence& seq, const BoxesStageResult& b) {
  if (!b.ran) return;
  std::vector<std::string> names(seq.numFrames());
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    names[i] = seq.frameName(i);
    io::writeFrameBoxes(dir / "boxes" / (names[i] + ".txt"), b.boxes_lidar[i]);
  }
  io::writeNuscenesJson(dir / "boxes" / "boxes.json", names, b.boxes_world,
                        "unilips moving-object boxes (world frame of poses/refined.txt)");
}

std::string lidarLogLines(const fs::path& input, const io::Sequence& seq,
                          const LidarBranchResult& r) {
  return fmt::format(
      "input {} ({}, {} frames)\nodometry {:.2f} s ({} frames with the IMU prior)\n"
      "mos_init {:.2f} s more (f_mos runs beside the odometry, a few frames behind)\n",
      input.string(), seq.format(), seq.numFrames(), r.odometry_s, r.frames_with_imu, r.mos_s);
}

std::string mappingLogLines(const MappingStageResult& r) {
  return fmt::format(
      "mapping {:.2f} s ({} keyframes, {} verified loops)\n"
      "static map {:.2f} s ({} points)\n",
      r.mapping_s, r.refined.keyframes.size(), r.refined.loops.size(), r.map_s,
      r.map.points.size());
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
      "outputs {:.2f}): M_refined keeps {} map points ({} left out as short-lived trails)\n",
      f.accumulate_s + f.propagate_s + f.iwu_s + f.outputs_s, f.accumulate_s, f.propagate_s,
      f.iwu_s, f.outputs_s, f.refined_points, f.dropped_short_lived);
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

}  // namespace unilips::pipeline
