#pragma once
// `unilips run`: the pipeline stages on any readable sequence, into the output folder layout of
// DESIGN.md. Written so far: poses/odometry.txt, mos_init/<frame>.label, poses/refined.txt,
// map/static.ply, lifted/<frame>.label (when the log has 2D label maps), labels/<frame>.label
// (final semantics, movers as moving-*), mos/<frame>.label, map/refined.ply, boxes/<frame>.txt
// (LiDAR frame) and boxes/boxes.json (nuScenes-style, world frame), dense/velodyne/<frame>.bin
// and dense/depth_<camera>/<frame>.png, run.yaml, log.txt
// and metrics.json (figures against the log's ground truth
// when it has some). The folder is built as OUT.partial and renamed when complete.
//
// Resuming: every stage leaves a checkpoint in state/<stage>.bin (see stage_state.hpp). A run
// into a folder that holds one (OUT.partial of a killed run, or a finished OUT, which is moved
// to OUT.partial while it is brought up to date) skips each stage whose key still matches: same
// input, same settings of that stage and of every stage before it, same unilips state version.
// The stages are deterministic, so a resumed run writes the same files as an uninterrupted one
// (metrics.json's runtime.* of kept stages are those of the run that computed them). overwrite:
// start from nothing.
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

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
  bool overwrite = false;  // recompute everything (else: resume / bring OUT up to date)
};

struct RunSummary {
  std::size_t frames = 0;
  std::string metrics_json;                 // the metrics.json text
  std::vector<std::string> stages_run;      // lidar, mapping, image, fusion, boxes, densify
  std::vector<std::string> stages_skipped;  // up to date: kept from an earlier run
};

RunSummary runPipeline(const std::filesystem::path& input, const std::filesystem::path& out,
                       const RunConfig& config, const Progress& progress = {});

}  // namespace unilips::pipeline
