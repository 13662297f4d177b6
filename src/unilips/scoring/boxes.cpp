// Boxes: nuScenes mAP / NDS of per-frame box files or a nuScenes results JSON against the log's
// ground-truth boxes (moving ones only by default, as pipeline/boxes_stage.cpp scores them).
#include <cmath>

#include "unilips/io/boxes_file.hpp"
#include "unilips/scoring/products.hpp"

namespace unilips::scoring::detail {
namespace fs = std::filesystem;

namespace {

// Boxes of the world frame moved into the LiDAR frame of T_world_lidar (centre, heading,
// velocity), as pipeline::toLidarFrame.
std::vector<core::Box3> toLidarFrame(std::vector<core::Box3> boxes,
                                     const Eigen::Isometry3d& T_world_lidar) {
  const Eigen::Isometry3d T = T_world_lidar.inverse();
  for (core::Box3& b : boxes) {
    b.centre = T * b.centre;
    const Eigen::Vector3d heading =
        T.linear() * Eigen::Vector3d(std::cos(b.yaw), std::sin(b.yaw), 0);
    b.yaw = std::atan2(heading.y(), heading.x());
    b.velocity_xy =
        (T.linear() * Eigen::Vector3d(b.velocity_xy.x(), b.velocity_xy.y(), 0)).head<2>();
  }
  return boxes;
}

}  // namespace

void scoreBoxes(const fs::path& pred, const io::Sequence& gt, const std::optional<PredPoses>& poses,
                const EvalOptions& options, EvalResult& result) {
  PredFiles files(pred / "boxes", ".txt");
  const fs::path json = pred / "boxes" / "boxes.json";
  std::map<std::string, std::vector<core::Box3>> json_boxes;
  std::error_code ec;
  const bool use_json = files.empty() && fs::is_regular_file(json, ec);
  if (use_json) {
    json_boxes = io::readNuscenesJson(json);
    std::vector<std::string> names;
    for (const auto& kv : json_boxes) names.push_back(kv.first);
    files = PredFiles(json, names);
  }
  if (files.empty() && !use_json) return;
  ProductReport report{"boxes", use_json ? json : files.dir()};
  std::vector<eval::DetectionFrame> frames;
  const auto truth = [&](std::size_t i) {
    auto boxes = gt.boxes(i);
    if (boxes && !options.boxes_all) std::erase_if(*boxes, [](const auto& b) { return !b.moving; });
    return boxes;
  };
  const bool any = forEachFrame(
      gt, files, options.allow_missing, report, truth,
      [&](std::size_t i, const fs::path& f, const std::vector<core::Box3>& t) {
        if (!use_json) {
          frames.push_back({t, io::readFrameBoxes(f)});
        } else if (poses) {
          frames.push_back({t, toLidarFrame(json_boxes.at(gt.frameName(i)), poses->poses[i])});
        } else {
          frames.push_back({t, json_boxes.at(gt.frameName(i))});
        }
      });
  finish(report, any, "the ground truth has no boxes");
  if (report.scored) {
    result.boxes = eval::evaluateDetection(frames, options.detection);
    eval::DetectionEvalConfig paper = eval::paperSingleThresholdConfig();
    paper.classes = options.detection.classes;
    result.boxes_6m = eval::evaluateDetection(frames, paper);
    std::string note = options.boxes_all ? "all ground-truth boxes" : "moving ground-truth boxes";
    if (use_json) {
      note += poses ? "; JSON boxes moved from the world frame of " +
                          poses->file.filename().string() + " into each LiDAR frame"
                    : "; JSON boxes read as LiDAR-frame boxes (no poses in the prediction)";
    }
    addNote(report, note);
  }
  result.products.push_back(report);
}

}  // namespace unilips::scoring::detail
