#include "unilips/scoring/evaluate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "unilips/core/labels.hpp"
#include "unilips/eval/semantic_reductions.hpp"
#include "unilips/io/error.hpp"
#include "unilips/scoring/products.hpp"

namespace unilips::scoring {
namespace fs = std::filesystem;

namespace detail {

void scoreOdometry(const std::optional<PredPoses>& poses, const io::Sequence& gt,
                   EvalResult& result) {
  if (!poses) return;
  ProductReport report{"odometry", poses->file};
  const auto reference = gt.referencePoses();
  if (!reference) {
    report.note = "skipped: the log has no reference trajectory";
  } else {
    // 100-800 m segments from every frame, plus 10 / 20 / 50 m for logs shorter than 100 m, as
    // the pipeline's odometry.* / mapping.* figures.
    result.odometry = eval::evaluateOdometry(poses->poses, *reference, {});
    report.scored = true;
    report.frames = static_cast<int>(poses->poses.size());
    report.note = "one pose per frame of the log, LiDAR frame";
  }
  result.products.push_back(report);
}

}  // namespace detail

EvalResult evaluateFolder(const fs::path& pred, const fs::path& gt_dir,
                          const EvalOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(pred, ec)) throw io::InputError(pred, "no such prediction folder");
  const std::unique_ptr<io::Sequence> gt = io::openSequence(gt_dir);
  EvalResult r;
  const std::optional<detail::PredPoses> poses = detail::readPredPoses(pred, *gt, options);
  const std::optional<detail::PredPoses> deskew = detail::deskewPoses(pred, *gt, poses);
  detail::scoreSemantics(pred, *gt, options, r);
  detail::scoreMos(pred, *gt, options, r);
  detail::scoreOdometry(poses, *gt, r);
  detail::scoreBoxes(pred, *gt, poses, options, r);
  detail::scoreDepth(pred, *gt, options, r);
  detail::scoreDensity(pred, *gt, deskew, options, r);
  detail::scoreMaps(pred, *gt, poses, deskew, options, r);
  if (r.products.empty()) {
    throw io::InputError(pred,
                         "holds no prediction in a known layout (labels/, predictions/, mos/, "
                         "mos_init/, poses/, boxes/, dense/, map/)");
  }
  return r;
}

namespace {

std::string binKey(double lo, double hi) {
  return fmt::format("_{:g}_{:g}", lo, hi);
}

void putDetection(std::map<std::string, double>& m, const eval::DetectionMetrics& d,
                  const eval::DetectionMetrics& d6) {
  m["boxes.map"] = d.map_pct;
  m["boxes.nds"] = d.nds_pct;
  m["boxes.ate_m"] = d.mate_m;
  m["boxes.ase"] = d.mase;
  m["boxes.aoe_rad"] = d.maoe_rad;
  m["boxes.ave_mps"] = d.mave_mps;
  m["boxes.map_6m"] = d6.map_pct;
  m["boxes.nds_6m"] = d6.nds_pct;
  for (const auto& c : d.per_class) {
    m["boxes.ap." + std::string(core::labelName(c.label))] = c.ap_pct;
    m["boxes.gt." + std::string(core::labelName(c.label))] = c.num_gt;
  }
}

void putMap(std::map<std::string, double>& m, const std::string& prefix, const MapResult& r) {
  m[prefix + ".sa"] = r.scores.sa_pct;
  m[prefix + ".da"] = r.scores.da_pct;
  m[prefix + ".aa"] = r.scores.aa_pct;
  m[prefix + ".ha"] = r.scores.ha_pct;
  m[prefix + ".sa_parked"] = r.parked_kept_pct;
}

}  // namespace

std::map<std::string, double> EvalResult::metrics() const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, double> m;
  if (semantics) {
    // semantics.miou is the pipeline's semantics.miou_final_all (every point of every scan); the
    // pipeline's semantics.miou_final is over the camera view only and has no equal here.
    const eval::IoUResult iou = eval::computeIoU(*semantics);
    m["semantics.miou"] = iou.miou_pct;
    m["semantics.points"] = static_cast<double>(semantics->total());
    for (int c = 1; c < eval::kNumTrainClasses; ++c)
      if (iou.defined[c])
        m["semantics.iou." + std::string(eval::trainClassName(c))] = iou.iou_pct[c];
    m["semantics.classes11_miou"] = eval::computeReducedIoU(*semantics, eval::classes11()).miou_pct;
    m["semantics.cat_miou"] = eval::computeReducedIoU(*semantics, eval::categories6()).miou_pct;
  }
  // mos.iou / mos_init.iou: the pipeline's keys of the same names (written when defined).
  if (mos && mos->defined()) m["mos.iou"] = mos->iouPct();
  if (mos_init && mos_init->defined()) m["mos_init.iou"] = mos_init->iouPct();
  if (odometry) {
    // The pipeline's odometry.* for poses/odometry.txt, mapping.* for poses/refined.txt.
    m["odometry.t_rel_pct"] = odometry->t_rel_pct;
    m["odometry.r_rel_deg_per_m"] = odometry->r_rel_deg_per_m;
    m["odometry.ate_m"] = odometry->ate_m;
    m["odometry.ate_rot_deg"] = odometry->ate_rot_deg_unaligned;
    m["odometry.final_drift_pct"] = odometry->final_drift_pct;
    m["odometry.path_length_m"] = odometry->path_length_m;
    m["odometry.segments"] = odometry->segments;
  }
  if (boxes && boxes_6m) putDetection(m, *boxes, *boxes_6m);
  for (const eval::DepthBinMetrics& d : depth) {
    const std::string k = binKey(d.lo_m, d.hi_m);
    m["depth.mae" + k] = d.mae_m;
    m["depth.rmse" + k] = d.rmse_m;
    m["depth.imae" + k] = d.imae;
    m["depth.irmse" + k] = d.irmse;
    m["depth.coverage_pct" + k] = 100.0 * d.coverage;
    m["depth.pixels" + k] = static_cast<double>(d.pixels);
  }
  if (density_dense && density_raw) {
    std::size_t dense_all = 0, raw_all = 0;
    for (std::size_t b = 0; b < density_raw->size(); ++b) {
      const std::size_t n = (*density_dense)[b], raw = (*density_raw)[b];
      dense_all += n;
      raw_all += raw;
      m["depth.density_ratio" + binKey(density_bin_edges_m[b], density_bin_edges_m[b + 1])] =
          raw ? static_cast<double>(n) / static_cast<double>(raw) : kNaN;
    }
    m["depth.density_ratio"] =
        raw_all ? static_cast<double>(dense_all) / static_cast<double>(raw_all) : kNaN;
  }
  if (map) putMap(m, "map", *map);
  if (map_init) putMap(m, "map_init", *map_init);
  return m;
}

std::string EvalResult::toJson() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [k, v] : metrics()) j[k] = v;  // NaN dumps as null
  return j.dump(2) + "\n";
}

std::string formatTable(const EvalResult& result) {
  std::string out =
      fmt::format("{:<10} {:<8} {:>6}  {}\n", "product", "status", "frames", "source");
  for (const ProductReport& p : result.products) {
    out += fmt::format("{:<10} {:<8} {:>6}  {}\n", p.product, p.scored ? "scored" : "skipped",
                       p.frames, p.source.string());
    if (!p.note.empty()) out += fmt::format("{:<10} {:<8} {:>6}  ({})\n", "", "", "", p.note);
    if (p.extra > 0)
      out += fmt::format("{:<27}({} prediction files name no frame of the log; ignored)\n", "",
                         p.extra);
  }
  const std::map<std::string, double> m = result.metrics();
  if (m.empty()) return out + "\nno figures: nothing in the prediction has ground truth\n";
  out += fmt::format("\n{:<36} {:>14}\n", "metric", "value");
  for (const auto& [k, v] : m)
    out += std::isfinite(v) ? fmt::format("{:<36} {:>14.4f}\n", k, v)
                            : fmt::format("{:<36} {:>14}\n", k, "n/a");
  return out;
}

}  // namespace unilips::scoring
