#include "commands.hpp"

#include <fmt/format.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "progress.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/report/report.hpp"

namespace unilips::app {
namespace fs = std::filesystem;

int runSimulate(const sim::SimConfig& config, const fs::path& out) {
  ProgressBar bar("simulate");
  const sim::SimSummary s =
      sim::simulate(config, out, [&](int done, int total) { bar.update(done, total); });
  fmt::print(
      "wrote {}\n  {} frames over {:.1f} s, ego path {:.1f} m\n  {:.0f} points per scan"
      "\n  world: {} static triangles, {} moving actors, {} parked vehicles\n"
      "  took {:.1f} s ({:.1f} frames/s)\n",
      out.string(), s.frames, s.duration_s, s.path_length_m, s.mean_points_per_scan,
      s.static_triangles, s.moving_actors, s.parked_vehicles, s.seconds,
      s.frames / std::max(s.seconds, 1e-9));
  return 0;
}

int runInfo(const fs::path& dir) {
  const auto seq = io::openSequence(dir);
  const std::size_t n = seq->numFrames();
  fmt::print("{}\n  format: {}\n  frames: {}", dir.string(), seq->format(), n);
  if (n > 0)
    fmt::print(" ({} .. {})\n  time span: {:.3f} s\n", seq->frameName(0), seq->frameName(n - 1),
               seq->frameTime(n - 1) - seq->frameTime(0));
  const core::PointCloud first = seq->scan(0);
  fmt::print("  lidar: {} points in the first scan, per-point time {}\n", first.size(),
             first.hasTime() ? "from the azimuth and sweep times" : "unknown");
  for (const auto& c : seq->cameras())
    fmt::print("  camera {}: {}x{}, fx {:.1f}\n", c.name, c.width, c.height, c.P(0, 0));
  const auto& imu = seq->imu();
  if (!imu.empty())
    fmt::print("  imu: {} samples, {:.1f} Hz\n", imu.size(),
               imu.size() > 1 ? (imu.size() - 1) / (imu.back().t - imu.front().t) : 0.0);
  if (const auto poses = seq->referencePoses()) {
    double length = 0;
    for (std::size_t i = 1; i < poses->size(); ++i)
      length += ((*poses)[i].translation() - (*poses)[i - 1].translation()).norm();
    fmt::print("  reference trajectory: {} poses, {:.1f} m\n", poses->size(), length);
  }
  std::vector<std::string> truth;
  if (seq->labels(0)) truth.push_back("per-point labels");
  for (const char* sub :
       {"gt/poses.txt", "gt/boxes", "gt/depth_image_02", "gt/label_image_02", "seg2d/image_02"})
    if (fs::exists(dir / sub)) truth.push_back(sub);
  fmt::print("  ground truth: {}\n",
             truth.empty() ? "none" : fmt::format("{}", fmt::join(truth, ", ")));
  return 0;
}

namespace {

// The headline figures of metrics.json, one line per stage (absent keys are skipped).
void printSummary(const std::string& metrics_json) {
  const auto m = nlohmann::json::parse(metrics_json);
  const auto value = [&](const char* key) -> std::string {
    if (!m.contains(key) || !m[key].is_number()) return "-";
    const std::string k = key;
    const double v = m[key].get<double>();
    return k.size() > 2 && k.substr(k.size() - 2) == "_m" ? fmt::format("{:.3f}", v)
                                                          : fmt::format("{:.2f}", v);
  };
  const std::vector<std::pair<std::string, std::vector<std::pair<const char*, const char*>>>> rows =
      {{"odometry", {{"t_rel %", "odometry.t_rel_pct"}, {"ATE m", "odometry.ate_m"}}},
       {"mapping", {{"t_rel %", "mapping.t_rel_pct"}, {"ATE m", "mapping.ate_m"}}},
       {"moving objects", {{"f_mos IoU %", "mos_init.iou"}, {"final IoU %", "mos.iou"}}},
       {"static map", {{"SA %", "map.sa"}, {"DA %", "map.da"}, {"parked kept %", "map.sa_parked"}}},
       {"semantics (mIoU %)",
        {{"lifted", "semantics.miou_lifted"},
         {"propagated", "semantics.miou_propagated"},
         {"final", "semantics.miou_final"},
         {"6 categories", "semantics.cat_miou_final"}}},
       {"boxes (nuScenes)",
        {{"mAP %", "boxes.map"},
         {"NDS %", "boxes.nds"},
         {"ATE m", "boxes.ate_m"},
         {"AOE rad", "boxes.aoe_rad"}}},
       {"dense depth MAE m",
        {{"0-80", "depth.mae_0_80"},
         {"80-150", "depth.mae_80_150"},
         {"150-250", "depth.mae_150_250"},
         {"raw 0-80", "depth.raw_mae_0_80"},
         {"raw 80-150", "depth.raw_mae_80_150"},
         {"raw 150-250", "depth.raw_mae_150_250"}}},
       {"dense depth RMSE m",
        {{"0-80", "depth.rmse_0_80"},
         {"80-150", "depth.rmse_80_150"},
         {"150-250", "depth.rmse_150_250"}}},
       {"density x raw",
        {{"all", "depth.density_ratio"},
         {"0-80", "depth.density_ratio_0_80"},
         {"80-150", "depth.density_ratio_80_150"},
         {"150-250", "depth.density_ratio_150_250"}}},
       {"runtime s",
        {{"odometry", "runtime.odometry_s"},
         {"f_mos(extra)", "runtime.mos_init_s"},
         {"mapping", "runtime.mapping_s"},
         {"map", "runtime.static_map_s"},
         {"lifting", "runtime.lifting_s"},
         {"fusion", "runtime.fusion_s"},
         {"boxes", "runtime.boxes_s"},
         {"densify", "runtime.densify_s"}}}};
  fmt::print("\nsummary (metrics.json has every figure):\n");
  for (const auto& [stage, figures] : rows) {
    std::string line = fmt::format("  {:<19}", stage);
    bool any = false;
    for (const auto& [name, key] : figures) {
      any = any || (m.contains(key) && m[key].is_number());
      line += fmt::format("  {} {}", name, value(key));
    }
    if (any) fmt::print("{}\n", line);
  }
}

}  // namespace

int runRun(const fs::path& input, const fs::path& out, const pipeline::RunConfig& config) {
  std::map<std::string, ProgressBar> bars;
  const pipeline::RunSummary s =
      pipeline::runPipeline(input, out, config, [&](const std::string& stage, int done, int total) {
        bars.try_emplace(stage, stage).first->second.update(done, total);
      });
  std::vector<std::string> written;
  for (const char* sub :
       {"poses", "mos_init", "map", "seg2d", "lifted", "labels", "mos", "boxes", "dense"})
    if (fs::exists(out / sub)) written.push_back(std::string(sub) + "/");
  fmt::print("wrote {} ({} frames): {}, metrics.json, log.txt, run.yaml, state/\n", out.string(),
             s.frames, fmt::join(written, ", "));
  if (!s.stages_skipped.empty())
    fmt::print("  up to date, kept from the earlier run: {}\n  run now: {}\n",
               fmt::join(s.stages_skipped, ", "),
               s.stages_run.empty() ? std::string("none")
                                    : fmt::format("{}", fmt::join(s.stages_run, ", ")));
  printSummary(s.metrics_json);
  return 0;
}

int runDemo(const fs::path& out, int frames) {
  sim::SimConfig config;
  config.frames = frames;
  config.overwrite = true;
  const fs::path drive = out / "sim";
  fmt::print("unilips demo: simulating the default urban scene ({} frames) into {}\n", frames,
             drive.string());
  runSimulate(config, drive);
  runInfo(drive);
  pipeline::RunConfig run;
  run.overwrite = true;
  // The dense scans of 100 frames take 1.2 GB; the demo writes the depth maps only.
  run.densify.write_scans = false;
  fmt::print("\nunilips demo: running the pipeline into {}\n", (out / "run").string());
  const int rc = runRun(drive, out / "run", run);
  if (rc != 0) return rc;
  return runReport(out / "run", drive, out / "run" / "report");
}

int runReport(const fs::path& run_dir, const fs::path& input, const fs::path& report_dir) {
  const report::ReportResult r = report::writeReport(run_dir, input, report_dir);
  fmt::print("\nreport: {} ({} pictures of frame {}, {:.1f} s): {}\n", r.index.string(),
             r.pictures.size(), r.frame, r.seconds, fmt::join(r.pictures, ", "));
  for (const auto& why : r.skipped) fmt::print("  left out: {}\n", why);
  return 0;
}

}  // namespace unilips::app
