#include "unilips/pipeline/run.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <array>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "unilips/io/atomic_file.hpp"
#include "unilips/pipeline/background_write.hpp"
#include "unilips/pipeline/memory.hpp"
#include "unilips/pipeline/metrics.hpp"
#include "unilips/pipeline/run_outputs.hpp"
#include "unilips/pipeline/run_yaml.hpp"
#include "unilips/pipeline/scan_store.hpp"
#include "unilips/pipeline/stage_state.hpp"

namespace unilips::pipeline {
namespace fs = std::filesystem;
namespace {

// Bump when a stage's results change meaning: older checkpoints then count as absent.
constexpr const char* kStateVersion = "unilips 0.1.0 state 2";
constexpr std::array<const char*, 6> kStages = {"lidar",  "mapping", "image",
                                                "fusion", "boxes",   "densify"};
enum Stage { kLidar, kMapping, kImage, kFusion, kBoxes, kDensify };

// Top-level sections of run.yaml ("odometry" -> its header and indented lines).
std::map<std::string, std::string> yamlSections(const std::string& yaml) {
  std::map<std::string, std::string> sections;
  std::istringstream in(yaml);
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] != ' ') current = line.substr(0, line.find(':'));
    sections[current] += line + '\n';
  }
  return sections;
}

// Each stage's key: the keys before it and the settings it reads (run.hpp "Resuming"). The
// input's identity is its absolute path, format, frame count and first / last frame.
std::array<uint64_t, 6> stageKeys(const fs::path& input, const io::Sequence& seq,
                                  const RunConfig& config) {
  auto s = yamlSections(runYaml(input, config));
  const std::size_t n = seq.numFrames();
  const std::string identity = fmt::format(
      "{}\n{}{}{} {} {} {:.9f} {:.9f}\n", kStateVersion, s["version"], s["input"], seq.format(), n,
      seq.frameName(0) + "/" + seq.frameName(n - 1), seq.frameTime(0), seq.frameTime(n - 1));
  const std::array<std::string, 6> settings = {
      s["odometry"] + s["mos"], "mapping defaults\n", s["labels2d"] + s["lifting"] + s["fseg"],
      s["fusion"] + s["iwu"],   s["boxes"],           s["densify"]};
  std::array<uint64_t, 6> keys{};
  std::string chain = identity;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    keys[k] = stableHash(chain + kStages[k] + "\n" + settings[k]);
    chain = fmt::format("{:016x}\n", keys[k]);
  }
  return keys;
}

fs::path statePath(const fs::path& dir, Stage stage) {
  return dir / "state" / (std::string(kStages[stage]) + ".bin");
}

// Whether dir/state holds a stage checkpoint.
bool hasCheckpoint(const fs::path& dir) {
  std::error_code ec;
  for (const char* stage : kStages)
    if (fs::exists(dir / "state" / (std::string(stage) + ".bin"), ec)) return true;
  return false;
}

// A folder `unilips run` may work in: empty, or holding a run's checkpoints or run.yaml.
bool isRunFolder(const fs::path& dir) {
  return fs::is_empty(dir) || fs::exists(dir / "state") || fs::exists(dir / "run.yaml");
}

// Where this run works: OUT.partial, resumed when a killed run left it, or OUT itself moved
// there to be brought up to date. Returns true when the folder was created empty here.
bool prepareWorkFolder(const fs::path& out, const fs::path& tmp, bool overwrite) {
  if (fs::exists(out) && !isRunFolder(out))
    throw std::runtime_error(out.string() +
                             ": exists and is not a unilips run; refusing to replace it");
  if (overwrite) fs::remove_all(tmp);
  if (fs::exists(tmp)) {
    if (!isRunFolder(tmp))
      throw std::runtime_error(tmp.string() +
                               ": exists and is not a unilips run; remove it or pass --overwrite");
    return false;
  }
  if (fs::exists(out) && !overwrite) {
    fs::rename(out, tmp);
    return false;
  }
  fs::create_directories(tmp);
  return true;
}

// "resident X MB, peak Y MB" of this process (Linux /proc/self/status; empty elsewhere).
std::string memoryNote() {
  std::ifstream in("/proc/self/status");
  std::string line, rss, peak;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name;
    long kb = 0;
    fields >> name >> kb;
    if (name == "VmRSS:") rss = std::to_string(kb / 1024);
    if (name == "VmHWM:") peak = std::to_string(kb / 1024);
  }
  return rss.empty() ? std::string()
                     : fmt::format("  memory: resident {} MB, peak {} MB\n", rss, peak);
}

// Frees per-scan arrays no later stage reads (a vector's clear keeps its capacity; a
// ScanValues' file goes with it).
template <class T>
void release(std::vector<std::vector<T>>& per_scan) {
  std::vector<std::vector<T>>().swap(per_scan);
}
template <class T>
void release(ScanValues<T>& per_scan) {
  per_scan = ScanValues<T>{};
}
void release(core::ScanFlags& per_scan) {
  per_scan = core::ScanFlags{};
}

}  // namespace

RunSummary runPipeline(const fs::path& input, const fs::path& out_arg, const RunConfig& config,
                       const Progress& progress) {
  const fs::path out = io::folderPath(out_arg), tmp = io::partialPath(out);
  const auto seq = io::openSequence(input);
  if (seq->numFrames() == 0) throw std::runtime_error(input.string() + ": no LiDAR frames");
  const std::size_t n = seq->numFrames();
  // Label maps first: a bad model file or folder fails before the LiDAR branch runs.
  const auto label_source = makeLabelSource(config.image.labels, *seq);
  const auto keys = stageKeys(input, *seq, config);
  // A run that fails before finishing a stage leaves no folder behind; finished stages are kept
  // in OUT.partial for the next run to resume from.
  struct OnFailure {
    const fs::path& dir;
    bool fresh;
    bool done = false;
    ~OnFailure() {
      std::error_code ec;
      if (done) return;
      if (fresh && !hasCheckpoint(dir))
        fs::remove_all(dir, ec);
      else if (fs::exists(dir, ec))
        spdlog::warn("{}: finished stages kept; run the same command again to resume",
                     dir.string());
    }
  } guard{tmp, prepareWorkFolder(out, tmp, config.overwrite)};
  fs::create_directories(tmp / "state");
  // A killed run leaves its temporary per-scan files (*.tmp): they are rebuilt, never resumed.
  for (const auto& e : fs::directory_iterator(tmp / "state"))
    if (e.path().extension() == ".tmp") fs::remove(e.path());

  RunSummary summary;
  summary.frames = n;
  StageStamp stamp;
  // A stage that runs first drops its own checkpoint and every later one, and its old outputs.
  const auto begin = [&](Stage stage, std::initializer_list<const char*> outputs) {
    for (std::size_t k = stage; k < kStages.size(); ++k)
      fs::remove(statePath(tmp, static_cast<Stage>(k)));
    for (const char* o : outputs) fs::remove_all(tmp / o);
    summary.stages_run.push_back(kStages[stage]);
  };
  const auto skipped = [&](Stage stage, const std::optional<StageStamp>& s) {
    if (!s) return false;
    stamp = *s;
    summary.stages_skipped.push_back(kStages[stage]);
    return true;
  };
  const auto finish = [&](Stage stage, const std::string& log_lines) {
    releaseFreedMemory();  // the stage's freed memory back to the system: resident says what is
                           // held
    stamp.key = keys[stage];
    stamp.log += log_lines + memoryNote();
    io::writeTextAtomic(tmp / "log.txt", stamp.log);
  };

  // The stages' results; the background write (destroyed before them) reads them.
  LidarBranchResult lidar;
  MappingStageResult mapped;
  ImageStageResult lifted;
  FusionStageResult fused;
  BoxesStageResult boxed;
  BackgroundWrite written;
  ScanStore scans(tmp / "state" / "scans.tmp");  // deskewed, sensor frame; removed at the end
  if (!skipped(kLidar, loadLidarState(statePath(tmp, kLidar), keys[kLidar], lidar))) {
    begin(kLidar, {"poses/odometry.txt", "mos_init"});
    lidar =
        runLidarBranch(*seq, config.lidar, progress, false,
                       [&](std::size_t, const core::ScanPoints& points) { scans.append(points); });
    stamp.metrics = lidarBranchMetrics(*seq, lidar);
    finish(kLidar, lidarLogLines(input, *seq, lidar));
    written.start([&, stamp = stamp] {
      writeLidarOutputs(tmp, *seq, lidar);
      saveLidarState(statePath(tmp, kLidar), stamp, lidar);
    });
  }
  // Resumed after the LiDAR branch: the deskewed scans again from the log and the poses.
  const auto needScans = [&] {
    if (scans.size() == n) return;
    for (std::size_t i = 0; i < n; ++i) {
      scans.append(deskewedScan(*seq, i, lidar.poses).xyz);
      if (progress) progress("deskew", static_cast<int>(i + 1), static_cast<int>(n));
    }
  };

  if (!skipped(kMapping, loadMappingState(statePath(tmp, kMapping), keys[kMapping], mapped))) {
    begin(kMapping, {"poses/refined.txt", "map/static.ply"});
    needScans();
    if (progress) progress("mapping", 0, 1);
    MappingStageConfig mapping_config = config.mapping;
    mapping_config.use_imu = mapping_config.use_imu && config.lidar.use_imu;
    mapped = runMapping(*seq, scans, lidar.moving, lidar.poses, mapping_config);
    if (progress) progress("mapping", 1, 1);
    addMappingMetrics(*seq, mapped, stamp.metrics);
    finish(kMapping, mappingLogLines(mapped));
    written.start([&, stamp = stamp] {
      writeMappingOutputs(tmp, mapped);
      saveMappingState(statePath(tmp, kMapping), stamp, mapped);
    });
  }
  const auto& T_world_scan = mapped.refined.T_world_scan;
  written.wait();         // the LiDAR branch's files are written (from lidar.moving among others)
  release(lidar.moving);  // f_mos's flags: read by the mapping stage only

  if (!skipped(kImage,
               loadImageState(statePath(tmp, kImage), keys[kImage], lifted, tmp / "state"))) {
    begin(kImage, {"seg2d", "lifted"});
    needScans();
    lifted = runImageStage(*seq, scans, T_world_scan, config.image, label_source.get(), progress,
                           tmp / "seg2d", tmp / "state");
    addImageMetrics(lifted, stamp.metrics);
    finish(kImage, imageLogLines(lifted));
    written.start([&, stamp = stamp] {
      writeImageOutputs(tmp, *seq, lifted);
      saveImageState(statePath(tmp, kImage), stamp, lifted);
    });
  }

  if (!skipped(kFusion,
               loadFusionState(statePath(tmp, kFusion), keys[kFusion], fused, tmp / "state"))) {
    begin(kFusion, {"labels", "mos", "map/refined.ply"});
    needScans();
    fused = runFusion(*seq, scans, T_world_scan, mapped.map, lifted, config.fusion, config.mapping,
                      progress, tmp / "state");
    addFusionMetrics(fused, stamp.metrics);
    finish(kFusion, fusionLogLines(fused));
    written.start([&, stamp = stamp] {
      writeFusionOutputs(tmp, *seq, mapped.map, fused);
      saveFusionState(statePath(tmp, kFusion), stamp, fused);
    });
  }

  if (!skipped(kBoxes, loadBoxesState(statePath(tmp, kBoxes), keys[kBoxes], boxed))) {
    begin(kBoxes, {"boxes"});
    needScans();
    boxed =
        runBoxes(*seq, scans, T_world_scan, lifted.lifted, fused.moving, config.boxes, progress);
    addBoxesMetrics(boxed, stamp.metrics);
    finish(kBoxes, boxesLogLines(boxed));
    written.start([&, stamp = stamp] {
      writeBoxesOutputs(tmp, *seq, boxed);
      saveBoxesState(statePath(tmp, kBoxes), stamp, boxed);
    });
  } else {
    written.wait();
  }
  // The fusion's files are written: what only they and the checkpoints read is freed.
  release(lifted.in_view);  // read by the fusion's scoring only
  std::vector<uint32_t>().swap(mapped.map.observations);
  std::vector<float>().swap(fused.static_probability);

  if (!skipped(kDensify, loadStampOnly(statePath(tmp, kDensify), keys[kDensify]))) {
    begin(kDensify, {"dense"});
    needScans();
    release(lifted.lifted);
    const DensifyStageResult dense = runDensify(
        *seq, scans, T_world_scan, std::move(mapped.map.points), fused.map_labels, fused.in_refined,
        fused.labels, fused.moving, boxed.tracks, config.densify, tmp, progress);
    addDensifyMetrics(dense, stamp.metrics);
    finish(kDensify, densifyLogLines(dense));
    written.wait();
    saveStampOnly(statePath(tmp, kDensify), stamp);
  }
  written.wait();

  // A report of the earlier outputs would no longer show this run's.
  if (!summary.stages_run.empty()) fs::remove_all(tmp / "report");
  summary.metrics_json = metricsJson(stamp.metrics);
  io::writeTextAtomic(tmp / "metrics.json", summary.metrics_json);
  const auto list = [](const std::vector<std::string>& v) {
    return v.empty() ? std::string("none") : fmt::format("{}", fmt::join(v, ", "));
  };
  io::writeTextAtomic(
      tmp / "log.txt",
      stamp.log + fmt::format("stages run: {}\nstages up to date (kept): {}\n",
                              list(summary.stages_run), list(summary.stages_skipped)));
  io::writeTextAtomic(tmp / "run.yaml", runYaml(input, config));
  if (fs::exists(out)) fs::remove_all(out);
  scans.remove();
  fused = FusionStageResult{};  // the temporary per-scan files
  lifted = ImageStageResult{};
  fs::rename(tmp, out);
  guard.done = true;
  return summary;
}

}  // namespace unilips::pipeline
