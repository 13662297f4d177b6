#pragma once
// The files and log lines of each stage of `unilips run` (internal to run.cpp).
#include <filesystem>
#include <string>

#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/boxes_stage.hpp"
#include "unilips/pipeline/densify_stage.hpp"
#include "unilips/pipeline/fusion_stage.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/pipeline/mapping_stage.hpp"

namespace unilips::pipeline {

// poses/odometry.txt, mos_init/<frame>.label.
void writeLidarOutputs(const std::filesystem::path& dir, const io::Sequence& seq,
                       const LidarBranchResult& r);
// poses/refined.txt, map/static.ply (with the observation count per point).
void writeMappingOutputs(const std::filesystem::path& dir, const MappingStageResult& r);
// lifted/<frame>.label (when the stage ran).
void writeImageOutputs(const std::filesystem::path& dir, const io::Sequence& seq,
                       const ImageStageResult& r);
// labels/<frame>.label (when there are semantics), mos/<frame>.label, map/refined.ply.
void writeFusionOutputs(const std::filesystem::path& dir, const io::Sequence& seq,
                        const mapping::StaticMap& map, const FusionStageResult& r);
// boxes/<frame>.txt in each scan's LiDAR frame, boxes/boxes.json in the world frame.
void writeBoxesOutputs(const std::filesystem::path& dir, const io::Sequence& seq,
                       const BoxesStageResult& r);

std::string lidarLogLines(const std::filesystem::path& input, const io::Sequence& seq,
                          const LidarBranchResult& r);
std::string mappingLogLines(const MappingStageResult& r);
std::string imageLogLines(const ImageStageResult& r);
std::string fusionLogLines(const FusionStageResult& r);
std::string boxesLogLines(const BoxesStageResult& r);
std::string densifyLogLines(const DensifyStageResult& r);

}  // namespace unilips::pipeline
