// unilips command-line interface. CLI11 is included here only (heavy to compile).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "config_yaml.hpp"
#include "unilips/pipeline/heap_pages.hpp"

int main(int argc, char** argv) {
  using namespace unilips;
  // The long commands restart once with huge pages for the heap (pipeline/heap_pages.hpp).
  if (argc > 1 && (std::string(argv[1]) == "run" || std::string(argv[1]) == "demo"))
    pipeline::restartWithHeapHugePages(argv);
  CLI::App app{
      "unilips: unified LiDAR pseudo-labels (semantics, boxes, dense depth) from "
      "unlabeled driving logs"};
  app.require_subcommand(1);

  sim::SimConfig sim_config;
  pipeline::RunConfig run_config;
  // --config is applied before parsing, so options on the command line override the file.
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string file;
    if (a == "--config" && i + 1 < argc) file = argv[i + 1];
    if (a.rfind("--config=", 0) == 0) file = a.substr(9);
    if (file.empty()) continue;
    try {
      app::loadSimConfig(file, sim_config);
      app::loadRunConfig(file, run_config);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "unilips: error: %s\n", e.what());
      return 1;
    }
  }
  std::string scene, out, sim_config_file;
  auto* simulate =
      app.add_subcommand("simulate", "Render a simulated drive with exact ground truth");
  simulate->add_option("--config", sim_config_file,
                       "YAML config (see config/default.yaml); options given here win");
  simulate->add_option("--scene", scene, "urban | highway")
      ->check(CLI::IsMember({"urban", "highway"}))
      ->capture_default_str();
  simulate->add_option("--frames", sim_config.frames, "LiDAR sweeps (10 Hz)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  simulate->add_option("--seed", sim_config.world.seed, "Random seed (same seed, same files)")
      ->capture_default_str();
  simulate->add_option("--lidar", sim_config.lidar, "hdl64 | longrange")
      ->check(CLI::IsMember({"hdl64", "longrange"}))
      ->capture_default_str();
  simulate->add_flag("--loop", sim_config.world.loop,
                     "Urban: drive around a block back to the start");
  simulate
      ->add_option("--speed", sim_config.world.ego_speed_m_s, "Ego speed m/s (0 = scene default)")
      ->capture_default_str();
  simulate->add_option("--traffic", sim_config.world.traffic_density, "Traffic density factor")
      ->capture_default_str();
  simulate
      ->add_option("--camera-lag", sim_config.camera_lag_s,
                   "Camera delay after the LiDAR faces forward, s")
      ->capture_default_str();
  simulate
      ->add_option("--calib-error-deg", sim_config.calib_error_deg,
                   "Camera rotation calibration error, deg")
      ->capture_default_str();
  simulate
      ->add_option("--seg-strength", sim_config.segmenter.strength,
                   "Simulated 2D segmenter error strength (0 = perfect)")
      ->capture_default_str();
  simulate->add_flag(
      "--no-camera", [&](int64_t) { sim_config.camera = false; }, "Skip the camera");
  simulate->add_flag("--overwrite", sim_config.overwrite, "Replace OUT if it exists");
  simulate->add_option("--out", out, "Output drive folder")->required();

  std::string info_dir;
  auto* info = app.add_subcommand(
      "info", "Describe a log: frames, sensors, time span, trajectory, ground truth");
  info->add_option("dir", info_dir, "KITTI raw drive, KITTI odometry sequence or simulator output")
      ->required();

  std::string run_input, run_out, run_config_file;
  auto* run = app.add_subcommand(
      "run",
      "Run the pipeline on a log: odometry, moving-object flags, mapping, 2D-label lifting, "
      "fusion (semantics per scan, moving objects, refined map)");
  run->add_option("--config", run_config_file,
                  "YAML config (see config/default.yaml); options given here win");
  run->add_option("--input", run_input,
                  "KITTI raw drive, KITTI odometry sequence or simulator output")
      ->required();
  run->add_option("--out", run_out, "Output folder")->required();
  run->add_flag(
      "--no-imu", [&](int64_t) { run_config.lidar.use_imu = false; }, "Ignore the IMU");
  run->add_option("--max-range", run_config.lidar.odometry.max_range_m, "Odometry max range, m")

      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  run->add_option("--voxel", run_config.lidar.odometry.voxel_m, "Odometry map voxel, m")

      ->check(CLI::Range(0.05, 10.0))
      ->capture_default_str();
  run->add_option("--mos-window", run_config.lidar.mos.window,
                  "f_mos neighbouring scans on each side")

      ->check(CLI::Range(0, 50))
      ->capture_default_str();
  run->add_option("--labels2d", run_config.image.labels.source,
                  "2D label maps: auto | folder | ensemble (fseg: section of --config) | "
                  "simulator | none")
      ->check(CLI::IsMember({"auto", "folder", "ensemble", "simulator", "none"}))
      ->capture_default_str();
  run->add_option("--labels2d-folder", run_config.image.labels.folder,
                  "Folder of label maps <camera>/<frame>.png (implies --labels2d folder)")
      ->each([&](const std::string&) { run_config.image.labels.source = "folder"; });
  run->add_option("--label-table", run_config.image.labels.table,
                  "YAML table from the maps' label space to SemanticKITTI "
                  "(config/label_tables/*.yaml; default: the maps hold SemanticKITTI ids)");
  run->add_flag(
      "--no-occlusion-mask", [&](int64_t) { run_config.image.lifting.occlusion_mask = false; },
      "Lift labels onto every projected point, hidden ones included");
  run->add_flag("--overwrite", run_config.overwrite,
                "Recompute every stage (default: resume a killed run or bring OUT up to date, "
                "keeping the stages whose input and settings are unchanged)");

  bool run_report = false;
  run->add_flag("--report", run_report,
                "Also write the pictures and index page of the run into OUT/report");

  std::string report_run, report_input, report_out;
  auto* report = app.add_subcommand(
      "report",
      "Pictures of a finished run and an index page: the map by class with boxes and tracks, a "
      "scan next to the ground truth, dense next to raw depth, IoU per class");
  report->add_option("--run", report_run, "A `unilips run` output folder")->required();
  report->add_option("--input", report_input, "The log it read (default: the input in run.yaml)");
  report->add_option("--out", report_out, "Report folder (default: RUN/report)");

  std::string demo_out = "unilips_demo";
  int demo_frames = 100;
  auto* demo = app.add_subcommand("demo", "Run on the built-in simulated world");
  demo->add_option("--out", demo_out, "Output folder")->capture_default_str();
  demo->add_option("--frames", demo_frames, "Frames to simulate")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  std::string eval_pred, eval_gt, eval_out, eval_poses;
  scoring::EvalOptions eval_options;
  auto* eval = app.add_subcommand(
      "eval",
      "Score a prediction folder (labels/, mos/, poses/, boxes/, dense/, map/ in the standard "
      "formats) against a log's ground truth by the eval protocols");
  eval->add_option("--pred", eval_pred, "Prediction folder (e.g. a unilips run output)")
      ->required();
  eval->add_option("--gt", eval_gt,
                   "Log with ground truth (simulator output, KITTI raw / odometry)")
      ->required();
  eval->add_option("--poses", eval_poses,
                   "Poses file relative to --pred (default: poses/refined.txt, else "
                   "poses/odometry.txt, else poses/poses.txt)");
  eval->add_flag("--allow-missing", eval_options.allow_missing,
                 "Score only the frames that have a prediction (default: a missing frame is an "
                 "error)");
  eval->add_flag("--boxes-all", eval_options.boxes_all,
                 "Also score static ground-truth boxes (default: moving boxes only)");
  eval->add_option("--out", eval_out, "Write the figures as JSON (metrics.json keys)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*simulate) {
      if (!scene.empty()) sim_config.world.scene = sim::parseScene(scene);
      return app::runSimulate(sim_config, out);
    }
    if (*info) return app::runInfo(info_dir);
    if (*demo) return app::runDemo(demo_out, demo_frames);
    if (*report)
      return app::runReport(report_run, report_input,
                            report_out.empty() ? std::filesystem::path(report_run) / "report"
                                               : std::filesystem::path(report_out));
    if (*run) {
      const int rc = app::runRun(run_input, run_out, run_config);
      return rc != 0 || !run_report
                 ? rc
                 : app::runReport(run_out, run_input, std::filesystem::path(run_out) / "report");
    }
    if (*eval) {
      eval_options.poses_file = eval_poses;
      return app::runEval(eval_pred, eval_gt, eval_options, eval_out);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unilips: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
