#pragma once
// `unilips run`: the pipeline stages on any readable sequence, into the output folder layout of
// DESIGN.md. Written so far: poses/odometry.txt, mos_init/<frame>.label, poses/refined.txt,
// map/static.ply, lifted/<frame>.label (when the log has 2D label maps), labels/<frame>.label
// (final semantics, movers as moving-*), mos/<frame>.label, map/refined.ply, boxes/<frame>.txt
// (LiDAR frame) and boxes/boxes.json (nuScenes-style, world frame), dense/velodyne/<frame>.bin
// and dense/depth_<camera>/<frame>.png, run.yaml, log.txt
// and metrics.json (figures against the log's ground truth
// when it has some). The folder is built as OUT.partial and renamed when complete.
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "unilips/pipeline/boxes_stage.hpp"
#include "unilips/pipeline/densify_stage.hpp"
#include "unilips/pipeline/fusion_stage.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/pipeline/mapping_stage.hpp"

namespace unilips::pipeline {

struct RunConfig {
  LidarBranchConfig lidar;
  MappingStageConfig mapping;
  ImageStageConfig image;
  FusionStageConfig fusion;
  BoxesStageConfig boxes;
  DensifyStageConfig densify;
  bool overwrite = false;  // replace OUT when it is an earlier run's output
};

struct RunSummary {
  std::size_t frames = 0;
  std::string metrics_json;  // the metrics.json text
};

RunSummary runPipeline(const std::filesystem::path& input, const std::filesystem::path& out,
                       const RunConfig& config, const Progress& progress = {});

}  // namespace unilips::pipeline
