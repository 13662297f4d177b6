#pragma once
// The fusion branch over a sequence (§3.3, §3.4): the lifted labels of every scan are
// accumulated on their map points, propagated over the map (Algorithm 1) and read back per scan;
// the Iterative Weighted Update scores every map point's static probability over all scans and
// keeps M_refined = {P >= tau_s}; the final per-scan semantics come from M_refined (the lifted
// guess where a point has no map point), and the moving objects are the scan points M_refined
// does not explain, written as moving-* classes.
//
// With ground truth, semantics are scored (SemanticKITTI 19 classes, 11 classes, 6 categories)
// over the points in the camera view (comparable with the lifted labels) and over all points;
// moving objects with the MOS IoU; M_refined with the DynamicMap SA / DA.
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "unilips/eval/dynamic_map.hpp"
#include "unilips/eval/mos.hpp"
#include "unilips/eval/semantic.hpp"
#include "unilips/fusion/accumulation.hpp"
#include "unilips/fusion/iwu.hpp"
#include "unilips/fusion/propagation.hpp"
#include "unilips/fusion/short_lived.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/mapping/static_map.hpp"
#include "unilips/outputs/moving_objects.hpp"
#include "unilips/outputs/scan_semantics.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/pipeline/mapping_stage.hpp"
#include "unilips/pipeline/scan_values.hpp"

namespace unilips::pipeline {

struct FusionStageConfig {
  bool accumulate = true;  // ablation off: each scan keeps its own lifted labels (no map)
  bool propagate = true;   // ablation off: map labels are the accumulated arg-max only
  // Ours: movable-labelled map points seen by at most this many scans leave M_refined
  // (fusion::dropShortLivedMovable; 0 = off). 100-frame drive: DA 91.94 -> 93.30, SA 99.87 ->
  // 99.79, parked kept 99.75 %, MOS IoU 88.14 -> 88.90.
  std::size_t drop_movable_max_observations = 2;
  // Ours: unlabelled map points whose neighbourhood was observed only for a moment leave
  // M_refined (fusion::dropShortLivedUnlabelled; max_observations 0 = off).
  fusion::ShortLivedConfig short_lived;
  fusion::AccumulationConfig accumulation;
  fusion::PropagationConfig propagation;
  fusion::IwuConfig iwu;
  outputs::ScanSemanticsConfig semantics;
  outputs::MovingObjectsConfig moving;
};

struct FusionStageResult {
  bool has_semantics = false;             // the image stage gave lifted labels
  std::vector<uint16_t> map_labels;       // propagated label per point of M
  std::vector<float> static_probability;  // P per point of M after the IWU
  std::vector<uint8_t> in_refined;        // P >= tau_s: the point is in M_refined
  ScanValues<uint16_t> labels;            // final semantics per scan point (moving-* ids)
  ScanValues<uint8_t> moving;             // final moving flag per scan point
  bool has_scores = false;
  eval::ConfusionMatrix propagated_in_view, propagated_all, final_in_view, final_all;
  eval::MosConfusion mos;
  bool has_map_scores = false;
  eval::MapScores map_scores;  // M_refined
  double parked_kept_pct = 0;
  std::size_t refined_points = 0;
  std::size_t dropped_short_lived = 0;                                 // by the short-lived rule
  double accumulate_s = 0, propagate_s = 0, iwu_s = 0, outputs_s = 0;  // wall time
};

// scans / poses: the deskewed scans and refined poses T'; map: M; image: the lifted labels
// (image.ran = false: no semantics, moving objects and M_refined only). work_dir: where each scan
// point's nearest map point is kept between the search and its readers (8 bytes per scan point
// of the log; removed at the end) and the result's per-scan labels and flags are kept (removed
// with the result); empty = in memory.
FusionStageResult runFusion(const io::Sequence& seq, const core::ScanSource& scans,
                            const std::vector<Eigen::Isometry3d>& poses,
                            const mapping::StaticMap& map, const ImageStageResult& image,
                            const FusionStageConfig& config, const MappingStageConfig& scoring,
                            const Progress& progress = {},
                            const std::filesystem::path& work_dir = {});

}  // namespace unilips::pipeline
