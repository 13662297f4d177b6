// Prediction files matched to the log's frames, the prediction's poses, and the log's scans
// deskewed as the pipeline deskews them.
#include <algorithm>
#include <set>

#include "unilips/core/se3.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/odometry/deskew.hpp"
#include "unilips/scoring/products.hpp"

namespace unilips::scoring::detail {
namespace fs = std::filesystem;

PredFiles::PredFiles(const fs::path& dir, const std::string& ext) : dir_(dir) {
  for (const fs::path& f : io::sortedFiles(dir, ext)) by_frame_[f.stem().string()] = f;
}

PredFiles::PredFiles(const fs::path& file, const std::vector<std::string>& names) : dir_(file) {
  for (const std::string& n : names) by_frame_[n] = file;
}

std::optional<fs::path> PredFiles::find(const std::string& frame) const {
  const auto it = by_frame_.find(frame);
  if (it == by_frame_.end()) return std::nullopt;
  return it->second;
}

int PredFiles::countExtra(const io::Sequence& gt) const {
  std::set<std::string> frames;
  for (std::size_t i = 0; i < gt.numFrames(); ++i) frames.insert(gt.frameName(i));
  return static_cast<int>(std::count_if(by_frame_.begin(), by_frame_.end(),
                                        [&](const auto& kv) { return !frames.count(kv.first); }));
}

void missingFrame(const fs::path& dir, const std::string& frame, bool allow_missing,
                  ProductReport& report) {
  if (!allow_missing) {
    throw io::InputError(dir, "no prediction for frame " + frame +
                                  ", which has ground truth (--allow-missing scores only the "
                                  "frames present)");
  }
  ++report.missing;
}

void finish(ProductReport& report, bool any_truth, const std::string& no_truth_reason) {
  report.scored = any_truth && report.frames > 0;
  if (!any_truth) {
    report.note = "skipped: " + no_truth_reason;
  } else if (report.frames == 0) {
    report.note = "skipped: no frame has both a prediction and ground truth";
  }
  if (report.missing > 0) {
    if (!report.note.empty()) report.note += "; ";
    report.note += std::to_string(report.missing) + " frames with truth had no prediction";
  }
}

void addNote(ProductReport& report, const std::string& text) {
  report.note = report.note.empty() ? text : text + "; " + report.note;
}

namespace {

std::vector<Eigen::Isometry3d> readPoseFile(const fs::path& file, const io::Sequence& gt) {
  std::vector<Eigen::Isometry3d> poses = io::readKittiPoses(file);
  if (poses.size() != gt.numFrames()) {
    throw io::InputError(file, "has " + std::to_string(poses.size()) + " poses but the log has " +
                                   std::to_string(gt.numFrames()) + " frames");
  }
  return poses;
}

}  // namespace

std::optional<PredPoses> readPredPoses(const fs::path& pred, const io::Sequence& gt,
                                       const EvalOptions& options) {
  std::error_code ec;
  fs::path file;
  if (!options.poses_file.empty()) {
    file = options.poses_file.is_absolute() ? options.poses_file : pred / options.poses_file;
    if (!fs::is_regular_file(file, ec)) throw io::InputError(file, "no such poses file");
  } else {
    for (const char* name : {"refined.txt", "odometry.txt", "poses.txt"}) {
      if (fs::is_regular_file(pred / "poses" / name, ec)) {
        file = pred / "poses" / name;
        break;
      }
    }
    if (file.empty()) return std::nullopt;
  }
  return PredPoses{file, readPoseFile(file, gt)};
}

std::optional<PredPoses> deskewPoses(const fs::path& pred, const io::Sequence& gt,
                                     const std::optional<PredPoses>& fallback) {
  const fs::path odometry = pred / "poses" / "odometry.txt";
  std::error_code ec;
  if (fallback && fs::equivalent(fallback->file, odometry, ec)) return fallback;
  if (fs::is_regular_file(odometry, ec)) return PredPoses{odometry, readPoseFile(odometry, gt)};
  return fallback;
}

std::vector<Eigen::Vector3f> deskewedScan(const io::Sequence& gt, std::size_t i,
                                          const std::vector<Eigen::Isometry3d>* poses) {
  core::PointCloud cloud = gt.scan(i);
  if (!poses) return std::move(cloud.xyz);
  // Sweep timing as pipeline::frameTiming: from the sweep start/end times, else 10 Hz with the
  // pose at mid-sweep (s).
  double period_s = 0, t_ref_s = 0;
  if (const auto sweep = gt.sweepTimes(i)) {
    period_s = sweep->second - sweep->first;
    t_ref_s = gt.frameTime(i) - sweep->first;
  }
  if (!(period_s > 0)) {
    period_s = 0.1;
    t_ref_s = 0.05;
  }
  const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < poses->size() ? i + 1 : i;
  if (a == b) return std::move(cloud.xyz);
  // Central difference of the poses, scaled to one sweep period.
  const double dt = gt.frameTime(b) - gt.frameTime(a);
  const Eigen::Isometry3d rel = (*poses)[a].inverse() * (*poses)[b];
  const Eigen::Isometry3d delta =
      dt > 1e-6 ? core::expSE3(period_s / dt * core::logSE3(rel)) : Eigen::Isometry3d::Identity();
  return odometry::deskew(cloud, delta, period_s, t_ref_s);
}

}  // namespace unilips::scoring::detail
