// Per-point products: semantics (SemanticKITTI mIoU), moving objects (SemanticKITTI-MOS IoU),
// DynamicMap scores of maps, density of dense scans.
#include "unilips/core/labels.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/scoring/products.hpp"

namespace unilips::scoring::detail {
namespace fs = std::filesystem;

namespace {

constexpr const char* kNoLabels = "the ground truth has no per-point labels";

// labels/, else predictions/, else sequences/<gt folder name>/predictions/ (SemanticKITTI).
PredFiles semanticFiles(const fs::path& pred, const io::Sequence& gt) {
  const fs::path seq_name = gt.root().filename();
  for (const fs::path& dir :
       {pred / "labels", pred / "predictions", pred / "sequences" / seq_name / "predictions"}) {
    PredFiles files(dir, ".label");
    if (!files.empty()) return files;
  }
  return {};
}

// One MOS folder (mos/ or mos_init/) into `out`.
void scoreMosFolder(const std::string& product, const fs::path& dir, const io::Sequence& gt,
                    const EvalOptions& options, EvalResult& result,
                    std::optional<eval::MosConfusion>& out) {
  const PredFiles files(dir, ".label");
  if (files.empty()) return;
  ProductReport report{product, dir};
  eval::MosConfusion mos;
  const bool truth = forEachFrame(
      gt, files, options.allow_missing, report, [&](std::size_t i) { return gt.labels(i); },
      [&](std::size_t, const fs::path& f, const std::vector<uint32_t>& t) {
        mos.add(io::readLabels(f, t.size()), t);  // 251-259 moving, any other id static
      });
  finish(report, truth, kNoLabels);
  if (report.scored) {
    out = mos;
    if (!mos.defined()) addNote(report, "IoU undefined: no moving point predicted or present");
  }
  result.products.push_back(report);
}

}  // namespace

void scoreSemantics(const fs::path& pred, const io::Sequence& gt, const EvalOptions& options,
                    EvalResult& result) {
  const PredFiles files = semanticFiles(pred, gt);
  if (files.empty()) return;
  ProductReport report{"semantics", files.dir()};
  eval::ConfusionMatrix cm;
  const bool truth = forEachFrame(
      gt, files, options.allow_missing, report, [&](std::size_t i) { return gt.labels(i); },
      [&](std::size_t, const fs::path& f, const std::vector<uint32_t>& t) {
        cm.addLabels(io::readLabels(f, t.size()), t);
      });
  finish(report, truth, kNoLabels);
  if (report.scored) {
    result.semantics = cm;
    addNote(report,
            "all points; classes absent from both prediction and truth are undefined and left out "
            "of the mean");
  }
  result.products.push_back(report);
}

void scoreMos(const fs::path& pred, const io::Sequence& gt, const EvalOptions& options,
              EvalResult& result) {
  scoreMosFolder("mos", pred / "mos", gt, options, result, result.mos);
  scoreMosFolder("mos_init", pred / "mos_init", gt, options, result, result.mos_init);
}

void scoreMaps(const fs::path& pred, const io::Sequence& gt, const std::optional<PredPoses>& poses,
               const std::optional<PredPoses>& deskew, const EvalOptions& options,
               EvalResult& result) {
  struct Entry {
    std::string product;
    fs::path file;
    std::optional<MapResult>* out;
  };
  std::vector<Entry> maps;
  std::error_code ec;
  for (const Entry& e : {Entry{"map", pred / "map" / "refined.ply", &result.map},
                         Entry{"map_init", pred / "map" / "static.ply", &result.map_init}})
    if (fs::is_regular_file(e.file, ec)) maps.push_back(e);
  if (maps.empty()) return;
  if (!poses) {
    for (const Entry& e : maps)
      result.products.push_back({e.product, e.file, false,
                                 "skipped: needs the prediction's poses (poses/) to place the "
                                 "ground-truth points in the map's frame"});
    return;
  }
  // The ground-truth map as pipeline::scoreMap builds it: every stride-th labelled point of
  // every deskewed scan placed in the world by the prediction's poses (float math, as there).
  std::vector<Eigen::Vector3f> gt_points, parked;
  std::vector<uint8_t> gt_dynamic;
  int frames = 0;
  const std::size_t stride = static_cast<std::size_t>(std::max(1, options.map_point_stride));
  for (std::size_t i = 0; i < gt.numFrames(); ++i) {
    const auto labels = gt.labels(i);
    if (!labels) continue;
    const std::vector<Eigen::Vector3f> scan =
        deskewedScan(gt, i, deskew ? &deskew->poses : nullptr);
    ++frames;
    const Eigen::Isometry3f T = poses->poses[i].cast<float>();
    for (std::size_t k = 0; k < scan.size() && k < labels->size(); k += stride) {
      const uint16_t sem = core::semanticOf((*labels)[k]);
      if (sem == core::label::kUnlabeled || sem == core::label::kOutlier) continue;
      gt_points.push_back(T * scan[k]);
      gt_dynamic.push_back(core::isMoving(sem));
      if (core::isMovable(sem) && !core::isMoving(sem)) parked.push_back(gt_points.back());
    }
  }
  for (const Entry& e : maps) {
    ProductReport report{e.product, e.file};
    report.frames = frames;
    finish(report, frames > 0, kNoLabels);
    if (report.scored) {
      const io::PlyData map = io::readPly(e.file);
      MapResult r;
      r.scores = eval::evaluateDynamicMap(gt_points, gt_dynamic, map.xyz, options.map_min_dis_m);
      r.parked_kept_pct = eval::evaluateDynamicMap(parked, std::vector<uint8_t>(parked.size(), 0),
                                                   map.xyz, options.map_min_dis_m)
                              .sa_pct;
      *e.out = r;
      addNote(report, "ground-truth points placed with " + poses->file.filename().string() +
                          (deskew ? ", deskewed with " + deskew->file.filename().string() : ""));
    }
    result.products.push_back(report);
  }
}

void scoreDensity(const fs::path& pred, const io::Sequence& gt,
                  const std::optional<PredPoses>& deskew, const EvalOptions& options,
                  EvalResult& result) {
  const PredFiles files(pred / "dense" / "velodyne", ".bin");
  if (files.empty()) return;
  ProductReport report{"density", files.dir()};
  eval::DensityAccumulator density(options.depth_bin_edges_m);
  const auto raw = [&](std::size_t i) {
    return std::optional(deskewedScan(gt, i, deskew ? &deskew->poses : nullptr));
  };
  const bool truth =
      forEachFrame(gt, files, options.allow_missing, report, raw,
                   [&](std::size_t, const fs::path& f, const std::vector<Eigen::Vector3f>& scan) {
                     density.addPoints(io::readKittiBin(f).xyz, scan);
                   });
  finish(report, truth, "the log has no scans");
  if (report.scored) {
    result.density_dense = density.denseCounts();
    result.density_raw = density.rawCounts();
    result.density_bin_edges_m = options.depth_bin_edges_m;
    addNote(report, deskew ? "raw scans deskewed with " + deskew->file.filename().string()
                           : "raw scans as read (no poses in the prediction to deskew them)");
  }
  result.products.push_back(report);
}

}  // namespace unilips::scoring::detail
