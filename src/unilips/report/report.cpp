#include "unilips/report/report.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "unilips/core/labels.hpp"
#include "unilips/io/atomic_file.hpp"
#include "unilips/io/boxes_file.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/outputs/densify/depth_map.hpp"
#include "unilips/report/html.hpp"

namespace unilips::report {
namespace fs = std::filesystem;
namespace {

// The 19 evaluated SemanticKITTI classes, in training-id order (eval::trainClassName).
constexpr const char* kTrainClasses[] = {
    "car",          "bicycle", "motorcycle", "truck",    "other-vehicle", "person",   "bicyclist",
    "motorcyclist", "road",    "parking",    "sidewalk", "other-ground",  "building", "fence",
    "vegetation",   "trunk",   "terrain",    "pole",     "traffic-sign"};

std::string fmtCount(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.0f", v);
  std::string s = text, out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

std::map<std::string, double> readMetrics(const fs::path& path) {
  std::map<std::string, double> out;
  if (!fs::exists(path)) return out;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(io::readFileBytes(path));
  } catch (const nlohmann::json::exception& e) {
    throw io::InputError(path, std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw io::InputError(path, "not a JSON object");
  for (const auto& [k, v] : j.items())
    if (v.is_number()) out[k] = v.get<double>();  // null (NaN) figures are left out
  return out;
}

// The `input:` line of run.yaml, empty when absent.
fs::path inputOfRun(const fs::path& run_dir) {
  std::ifstream in(run_dir / "run.yaml");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("input: ", 0) == 0) return line.substr(7);
  return {};
}

struct Context {
  fs::path run, tmp;
  const ReportSettings& settings;
  std::unique_ptr<io::Sequence> seq;
  std::optional<std::size_t> index;  // frame in seq
  std::string frame;                 // its name
  std::optional<core::PointCloud> scan;
  ReportResult result;
  std::vector<Figure> figures;

  const core::PointCloud& frameScan() {
    if (!scan) scan = seq->scan(*index);
    return *scan;
  }
  void write(const std::string& file, const cv::Mat& image, const std::string& title,
             const std::string& caption) {
    io::writeRgbPng(tmp / file, image);
    result.pictures.push_back(file);
    figures.push_back({file, title, caption});
  }
  void skip(const std::string& file, const std::string& why) {
    result.skipped.push_back(file + ": " + why);
  }
};

void birdsEye(Context& c) {
  const fs::path ply_path = c.run / "map/refined.ply";
  if (!fs::exists(ply_path)) return c.skip("birds_eye.png", "no map/refined.ply in the run");
  const io::PlyData ply = io::readPly(ply_path);
  std::vector<uint16_t> labels(ply.xyz.size(), 0);
  if (const io::PlyField* f = ply.field("label"))
    for (std::size_t i = 0; i < labels.size() && i < f->size(); ++i)
      labels[i] = f->isFloat() ? static_cast<uint16_t>(f->f32[i]) : core::semanticOf(f->u32[i]);
  BirdsEyeScene scene{ply.xyz, labels, {}, {}, {}};
  fs::path poses = c.run / "poses/refined.txt";
  if (!fs::exists(poses)) poses = c.run / "poses/odometry.txt";
  if (fs::exists(poses))
    for (const auto& T : io::readKittiPoses(poses))
      scene.trajectory.push_back(T.translation().head<2>());
  std::map<int, Trail> trails;
  std::map<int, core::Box3> last;
  if (fs::exists(c.run / "boxes/boxes.json"))
    for (const auto& [frame, boxes] : io::readNuscenesJson(c.run / "boxes/boxes.json"))
      for (const core::Box3& b : boxes) {
        if (b.track_id < 0) continue;
        trails[b.track_id].track_id = b.track_id;
        trails[b.track_id].xy.push_back(b.centre.head<2>());
        last[b.track_id] = b;
      }
  for (auto& [id, t] : trails) scene.trails.push_back(std::move(t));
  for (const auto& [id, b] : last) scene.boxes.push_back(b);
  const BirdsEye bev = renderBirdsEye(scene, c.settings.birds_eye);
  char scale[64];
  std::snprintf(scale, sizeof scale, "%.2f m per pixel", bev.view.metres_per_pixel);
  c.write("birds_eye.png", bev.image, "Bird's-eye view of the map",
          fmtCount(static_cast<double>(ply.xyz.size())) +
              " points of map/refined.ply coloured by class (top-most point per pixel, " + scale +
              "); white: the ego trajectory (" + std::to_string(scene.trajectory.size()) +
              " poses, dot at the start, arrow at the end); " + std::to_string(last.size()) +
              " tracks, each in its own colour: the trail of its box centres and its last box "
              "(the line from the centre marks the heading).");
}

void scanLabels(Context& c) {
  const char* file = "scan_labels.png";
  if (!c.seq) return c.skip(file, "no input log to read the scan from");
  const fs::path label_path = c.run / "labels" / (c.frame + ".label");
  if (!fs::exists(label_path)) return c.skip(file, "no labels/" + c.frame + ".label in the run");
  const core::PointCloud& scan = c.frameScan();
  const std::vector<uint32_t> pred = io::readLabels(label_path, scan.size());
  const auto gt = c.seq->labels(*c.index);
  const ScanView v = renderScanView(
      scan.xyz, pred, gt ? std::optional<std::span<const uint32_t>>(*gt) : std::nullopt,
      c.settings.scan);
  std::string caption = "Frame " + c.frame + " from above (" + fmtCount(scan.size()) +
                        " points, the sensor at the centre, +x to the right): ";
  caption += gt ? "left the final labels of unilips (labels/" + c.frame +
                      ".label), right the log's ground truth. Grey: unlabeled."
                : "the final labels of unilips (labels/" + c.frame +
                      ".label); the log has no ground truth. Grey: unlabeled.";
  c.write(file, v.image, "Scan labels: unilips vs ground truth", caption);
}

void depth(Context& c) {
  const char* file = "depth.png";
  const std::string& cam_name = c.settings.camera;
  const fs::path dense_path = c.run / "dense" / ("depth_" + cam_name) / (c.frame + ".png");
  cv::Mat dense, raw, image;
  if (!c.frame.empty() && fs::exists(dense_path)) dense = io::readDepthPng(dense_path);
  if (c.seq) {
    const auto& cams = c.seq->cameras();
    for (std::size_t k = 0; k < cams.size(); ++k) {
      if (cams[k].name != cam_name) continue;
      raw = densify::projectDepth(c.frameScan().xyz, cams[k]);
      try {
        image = c.seq->image(k, *c.index);
      } catch (const std::exception&) {
        image = cv::Mat();  // the camera image is decoration: without it, a black background
      }
    }
  }
  if (dense.empty() && raw.empty())
    return c.skip(file, "neither dense/depth_" + cam_name + "/" + c.frame + ".png nor a camera " +
                            cam_name + " in the input log");
  const cv::Size size = dense.empty() ? raw.size() : dense.size();
  if (!raw.empty() && raw.size() != size) raw = cv::Mat();
  if (!image.empty() && (image.size() != size || image.type() != CV_8UC3)) image = cv::Mat();
  const DepthView v = renderDepthView(dense, raw, image, c.settings.depth);
  char scale[160];
  std::snprintf(scale, sizeof scale,
                "one colour scale, 0 to %g m (near red, far blue; deeper pixels take the far "
                "colour)",
                c.settings.depth.max_depth_m);
  c.write(file, v.image, "Depth: dense vs raw",
          "Camera " + cam_name + ", frame " + c.frame + ". Top: dense/depth_" + cam_name + "/" +
              c.frame + ".png" + (dense.empty() ? " (not in the run)" : "") + "; bottom: " +
              (raw.empty() ? "not available (no input log)" : "the raw scan projected into it") +
              "; " + scale +
              (image.empty() ? "." : "; the camera image, darkened, where a map has no depth."));
}

void classIou(Context& c, const std::map<std::string, double>& metrics) {
  const auto value = [&](const std::string& key) {
    const auto it = metrics.find(key);
    return it == metrics.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  };
  const auto has = [&](const std::string& prefix) {
    for (const char* name : kTrainClasses)
      if (std::isfinite(value(prefix + name))) return true;
    return false;
  };
  const bool final_ = has("semantics.iou_final."), lifted = has("semantics.iou_lifted.");
  if (!final_ && !lifted)
    return c.skip("class_iou.png", "metrics.json has no semantics.iou_final.<class> keys");
  std::vector<BarItem> items;
  for (const char* name : kTrainClasses) {
    BarItem it;
    it.name = name;
    it.value_pct =
        value(std::string(final_ ? "semantics.iou_final." : "semantics.iou_lifted.") + name);
    if (final_) it.reference_pct = value(std::string("semantics.iou_lifted.") + name);
    it.colour = toScalar(classColour(core::parseLabel(name).value_or(0)));
    items.push_back(it);
  }
  BarChartSettings s = c.settings.bars;
  if (!final_) s.title += " of the lifted 2D labels";
  if (final_ && lifted && s.reference_name.empty()) s.reference_name = "lifted 2D labels";
  const BarChart chart = renderBarChart(items, s);
  c.write("class_iou.png", chart.image, "Per-class IoU",
          std::string("IoU per SemanticKITTI class (points in the camera view, against the log's "
                      "ground truth): bars ") +
              (final_ ? "semantics.iou_final.<class>, black ticks semantics.iou_lifted.<class>"
                      : "semantics.iou_lifted.<class>") +
              "; dashed: the mean over the classes with a value; n/a: the class is in neither "
              "the prediction nor the ground truth.");
}

}  // namespace

ReportResult writeReport(const fs::path& run_dir, const fs::path& input_dir,
                         const fs::path& report_dir, const ReportSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!fs::is_directory(run_dir)) throw io::InputError(run_dir, "not a run folder");
  Context c{run_dir, io::partialPath(report_dir), settings, nullptr, {}, {}, {}, {}, {}};
  if (!input_dir.empty()) {
    c.seq = io::openSequence(input_dir);
  } else if (const fs::path in = inputOfRun(run_dir); !in.empty()) {
    try {
      c.seq = io::openSequence(in);
    } catch (const io::InputError&) {
      c.seq = nullptr;  // the log moved or is gone: the pictures needing it are skipped
    }
  }
  if (c.seq && c.seq->numFrames() > 0) {
    c.index = settings.frame.value_or(c.seq->numFrames() / 2);
    io::checkIndex(*c.index, c.seq->numFrames(), "report frame");
    c.frame = c.seq->frameName(*c.index);
  } else {
    c.seq = nullptr;
    auto files = io::sortedFiles(run_dir / "labels", ".label");
    if (files.empty())
      files = io::sortedFiles(run_dir / "dense" / ("depth_" + settings.camera), ".png");
    if (!files.empty()) {
      const std::size_t i = settings.frame.value_or(files.size() / 2);
      io::checkIndex(i, files.size(), "report frame");
      c.frame = files[i].stem();
    }
  }
  c.result.frame = c.frame;
  const std::map<std::string, double> metrics = readMetrics(run_dir / "metrics.json");
  const fs::path final_dir = io::folderPath(report_dir);
  if (fs::exists(final_dir) && !fs::is_empty(final_dir) && !fs::exists(final_dir / "index.html"))
    throw std::runtime_error(final_dir.string() +
                             ": exists and is not a report folder; not replacing it");

  fs::remove_all(c.tmp);
  fs::create_directories(c.tmp);
  try {
    birdsEye(c);
    scanLabels(c);
    depth(c);
    classIou(c, metrics);
    std::string sub = "run " + fs::absolute(run_dir).lexically_normal().string();
    if (c.seq) sub += ", input " + c.seq->root().string();
    if (!c.frame.empty()) sub += ", frame shown " + c.frame;
    io::writeTextAtomic(
        c.tmp / "index.html",
        indexHtml(settings.title, sub, headlineMetrics(metrics), c.figures, c.result.skipped));
    fs::remove_all(final_dir);
    fs::rename(c.tmp, final_dir);
    c.result.index = final_dir / "index.html";
  } catch (...) {
    std::error_code ec;
    fs::remove_all(c.tmp, ec);
    throw;
  }
  c.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c.result;
}

}  // namespace unilips::report
