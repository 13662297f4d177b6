#pragma once
// `unilips eval --pred DIR --gt DIR`: the metrics of src/unilips/eval on a prediction folder in
// the standard formats, against a log's ground truth, so that other tools are scored by the same
// protocols as unilips (../shared/METRICS.md). This module is the file-reading layer over
// unilips::eval, which never touches files.
//
// Prediction folder (the unilips run layout, DESIGN.md "The output folder"; every part optional):
//   labels/<frame>.label          SemanticKITTI labels (lower 16 bits semantic, moving-* allowed);
//                                 also predictions/<frame>.label or
//                                 sequences/<gt folder name>/predictions/<frame>.label
//   mos/<frame>.label             SemanticKITTI-MOS (251 moving, anything else static)
//   mos_init/<frame>.label        the same, the initial f_mos flags of a unilips run
//   poses/<file>.txt              KITTI poses T_lidar0_lidari (LiDAR frame, one line per frame
//                                 of the log); options.poses_file, else refined.txt, else
//                                 odometry.txt, else poses.txt
//   boxes/<frame>.txt             15-column box files, LiDAR frame at the frame time, or
//   boxes/boxes.json              nuScenes results, world frame of the chosen poses (as unilips
//                                 writes it); the per-frame files win when both exist
//   dense/depth_<camera>/<frame>.png   KITTI 16-bit depth PNG (depth * 256, 0 = none)
//   dense/velodyne/<frame>.bin    densified scans (sensor frame) -> density ratio vs the raw scan
//   map/refined.ply, map/static.ply    maps (world frame of the chosen poses) -> DynamicMap scores
// Ground truth: any log io::openSequence reads (simulator output, KITTI raw, KITTI odometry /
// SemanticKITTI): per-point labels, reference poses, boxes, depth images.
//
// Frames are matched by name (file stem = the log's frame name). A product present in the
// prediction whose truth the log lacks is reported as skipped, with the reason. A frame that has
// truth but no prediction file is an io::InputError naming it (unless allow_missing: then only
// the frames present are scored and the missing ones counted). Bad prediction files (wrong point
// count, unreadable, malformed) throw io::InputError naming the file and the problem.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "unilips/eval/depth.hpp"
#include "unilips/eval/detection.hpp"
#include "unilips/eval/dynamic_map.hpp"
#include "unilips/eval/mos.hpp"
#include "unilips/eval/odometry.hpp"
#include "unilips/eval/semantic.hpp"

namespace unilips::scoring {

struct EvalOptions {
  std::filesystem::path poses_file;  // relative to the prediction folder (or absolute); "" = auto
  bool allow_missing = false;        // score only the frames that have a prediction file
  bool boxes_all = false;            // also score static ground-truth boxes (default: moving only)
  std::vector<double> depth_bin_edges_m = {0, 80, 150, 250};  // depth / density bins, m
  // DynamicMap: every n-th labelled ground-truth point of every scan is scored, kept when the
  // map has a point within map_min_dis_m (the pipeline's defaults, MappingStageConfig).
  int map_point_stride = 10;
  double map_min_dis_m = 0.1;           // m
  eval::DetectionEvalConfig detection;  // nuScenes thresholds, classes and ranges
};

struct ProductReport {
  std::string product;           // semantics | mos | mos_init | odometry | boxes | depth | ...
  std::filesystem::path source;  // the prediction folder or file read
  bool scored = false;           // false: present in the prediction but skipped (see note)
  std::string note;              // why it was skipped, or remarks on how it was scored
  int frames = 0;                // frames scored
  int missing = 0;               // frames with truth but no prediction (allow_missing)
  int extra = 0;                 // prediction files naming no frame of the log (ignored)
};

struct MapResult {
  eval::MapScores scores;
  double parked_kept_pct = 0;  // SA over the parked (movable, not moving) vehicles, %
};

struct EvalResult {
  std::vector<ProductReport> products;  // one per product found in the prediction folder

  std::optional<eval::ConfusionMatrix> semantics;  // over every point of the scored frames
  std::optional<eval::MosConfusion> mos, mos_init;
  std::optional<eval::OdometryErrors> odometry;
  std::optional<eval::DetectionMetrics> boxes, boxes_6m;  // standard / paper's 6 m, 250 m
  std::vector<eval::DepthBinMetrics> depth;               // per bin; empty when not scored
  std::optional<std::vector<std::size_t>> density_dense, density_raw;  // points per bin
  std::vector<double> density_bin_edges_m;
  std::optional<MapResult> map, map_init;  // map/refined.ply, map/static.ply

  // Flat metrics.json-style keys (percentages 0-100, metres, seconds; NaN = undefined):
  //   semantics.miou / iou.<class> / classes11_miou / cat_miou / points (labelled points),
  //   mos.iou, mos_init.iou (when defined), odometry.t_rel_pct / r_rel_deg_per_m / ate_m /
  //   ate_rot_deg / final_drift_pct / path_length_m / segments, boxes.map / nds / ate_m / ase /
  //   aoe_rad / ave_mps / map_6m / nds_6m / ap.<class> / gt.<class> (scored truths),
  //   depth.mae_<lo>_<hi> / rmse / imae / irmse / coverage_pct / pixels,
  //   depth.density_ratio[_<lo>_<hi>], map.sa / da / aa / ha / sa_parked, map_init.* (the same
  //   of map/static.ply). On a unilips run folder each equals the run's metrics.json key of the
  //   same name, except semantics.miou = semantics.miou_final_all and, for poses/refined.txt,
  //   odometry.* = mapping.*; depth.mae / rmse differ by the PNG's 1/256 m steps.
  std::map<std::string, double> metrics() const;
  std::string toJson() const;  // metrics() as a JSON object, keys sorted, NaN as null
};

// Throws io::InputError (bad folders or files, missing frames) naming the file and the problem.
EvalResult evaluateFolder(const std::filesystem::path& pred, const std::filesystem::path& gt,
                          const EvalOptions& options = {});

// A human-readable summary: one line per product (status, frames, source, note), then the
// metrics.
std::string formatTable(const EvalResult& result);

}  // namespace unilips::scoring
