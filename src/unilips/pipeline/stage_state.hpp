#pragma once
// Stage checkpoints of `unilips run` (OUT/state/<stage>.bin): what a later stage needs from a
// finished one, bit-exact, so a resumed run continues where the killed one stopped and writes the
// same files as an uninterrupted run. Each file holds the stage's key (a hash of the unilips
// state version, the input's identity, the settings the stage reads and the keys of the stages
// before it), the metrics and log lines accumulated up to that stage, and the stage's results.
// Files are written atomically after the stage's outputs; a file that does not match its key,
// is truncated or is of another version counts as absent (the stage runs again).
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "unilips/pipeline/boxes_stage.hpp"
#include "unilips/pipeline/fusion_stage.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/pipeline/mapping_stage.hpp"

namespace unilips::pipeline {

// What every checkpoint carries besides the stage's own results.
struct StageStamp {
  uint64_t key = 0;
  std::map<std::string, double> metrics;  // metrics.json figures accumulated so far
  std::string log;                        // log.txt lines accumulated so far
};

// 64-bit FNV-1a of text (stable across builds and machines).
uint64_t stableHash(const std::string& text);

// path: OUT/state/<stage>.bin. The save functions throw std::runtime_error naming the file when
// it cannot be written; the load functions return nullopt when the file is absent, unreadable or
// was written for another key.
void saveLidarState(const std::filesystem::path& path, const StageStamp& stamp,
                    const LidarBranchResult& r);
std::optional<StageStamp> loadLidarState(const std::filesystem::path& path, uint64_t key,
                                         LidarBranchResult& r);

void saveMappingState(const std::filesystem::path& path, const StageStamp& stamp,
                      const MappingStageResult& r);
std::optional<StageStamp> loadMappingState(const std::filesystem::path& path, uint64_t key,
                                           MappingStageResult& r);

void saveImageState(const std::filesystem::path& path, const StageStamp& stamp,
                    const ImageStageResult& r);
// work_dir: where the lifted labels and in-view flags are kept (as runImageStage's); empty = in
// memory.
std::optional<StageStamp> loadImageState(const std::filesystem::path& path, uint64_t key,
                                         ImageStageResult& r,
                                         const std::filesystem::path& work_dir = {});

void saveFusionState(const std::filesystem::path& path, const StageStamp& stamp,
                     const FusionStageResult& r);
// work_dir: where the per-scan labels and flags are kept (as runFusion's); empty = in memory.
std::optional<StageStamp> loadFusionState(const std::filesystem::path& path, uint64_t key,
                                          FusionStageResult& r,
                                          const std::filesystem::path& work_dir = {});

void saveBoxesState(const std::filesystem::path& path, const StageStamp& stamp,
                    const BoxesStageResult& r);
std::optional<StageStamp> loadBoxesState(const std::filesystem::path& path, uint64_t key,
                                         BoxesStageResult& r);

// The last stage: its outputs are files only.
void saveStampOnly(const std::filesystem::path& path, const StageStamp& stamp);
std::optional<StageStamp> loadStampOnly(const std::filesystem::path& path, uint64_t key);

}  // namespace unilips::pipeline
