#pragma once
// Internal to unilips::scoring: finding prediction files, matching them to the log's frames,
// and one scorer per product (each appends its ProductReport and fills its part of the result).
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "unilips/io/sequence.hpp"
#include "unilips/scoring/evaluate.hpp"

namespace unilips::scoring::detail {

// Prediction files of one product, by frame name (file stem).
class PredFiles {
 public:
  PredFiles() = default;
  // dir/*ext (empty when dir does not exist).
  PredFiles(const std::filesystem::path& dir, const std::string& ext);
  // Frame names held in one file (a nuScenes JSON): every name maps to `file`.
  PredFiles(const std::filesystem::path& file, const std::vector<std::string>& names);

  bool empty() const { return by_frame_.empty(); }
  const std::filesystem::path& dir() const { return dir_; }
  std::optional<std::filesystem::path> find(const std::string& frame) const;
  int countExtra(const io::Sequence& gt) const;  // files naming no frame of the log

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::filesystem::path> by_frame_;
};

// A frame with truth but no prediction file: throws io::InputError naming dir and the frame
// unless allow_missing, which counts it in report.missing.
void missingFrame(const std::filesystem::path& dir, const std::string& frame, bool allow_missing,
                  ProductReport& report);

// For every frame of the log with truth (truth(i) -> std::optional<T>): score(i, file, truth)
// when the prediction has the frame, missingFrame otherwise. Fills report.frames / extra.
// Returns whether any frame had truth.
template <class TruthFn, class ScoreFn>
bool forEachFrame(const io::Sequence& gt, const PredFiles& files, bool allow_missing,
                  ProductReport& report, TruthFn truth, ScoreFn score) {
  bool any_truth = false;
  for (std::size_t i = 0; i < gt.numFrames(); ++i) {
    const auto t = truth(i);
    if (!t) continue;
    any_truth = true;
    const std::string name = gt.frameName(i);
    const auto file = files.find(name);
    if (!file) {
      missingFrame(files.dir(), name, allow_missing, report);
      continue;
    }
    score(i, *file, *t);
    ++report.frames;
  }
  report.extra = files.countExtra(gt);
  return any_truth;
}

// Sets report.scored (truth present and at least one frame scored) and the note when not.
void finish(ProductReport& report, bool any_truth, const std::string& no_truth_reason);
// Puts text in front of the report's note ("text; earlier note").
void addNote(ProductReport& report, const std::string& text);

// The prediction's poses (one per frame of the log), chosen as EvalOptions says.
struct PredPoses {
  std::filesystem::path file;
  std::vector<Eigen::Isometry3d> poses;  // T_lidar0_lidari
};
// Throws io::InputError on an explicit poses_file that does not exist, a malformed file or a
// pose count other than the log's frame count.
std::optional<PredPoses> readPredPoses(const std::filesystem::path& pred, const io::Sequence& gt,
                                       const EvalOptions& options);
// The poses the pipeline deskews scans with: poses/odometry.txt when present, else `fallback`.
std::optional<PredPoses> deskewPoses(const std::filesystem::path& pred, const io::Sequence& gt,
                                     const std::optional<PredPoses>& fallback);

// Scan i of the log as the pipeline's stages see it (pipeline::deskewedScan): moved to its frame
// time with the constant twist of the poses around it; as read when poses is null or the scan
// carries no per-point times. Sensor frame, m.
std::vector<Eigen::Vector3f> deskewedScan(const io::Sequence& gt, std::size_t i,
                                          const std::vector<Eigen::Isometry3d>* poses);

// The scorers (products.cpp, points.cpp, boxes.cpp, depth.cpp).
void scoreSemantics(const std::filesystem::path& pred, const io::Sequence& gt,
                    const EvalOptions& options, EvalResult& result);
void scoreMos(const std::filesystem::path& pred, const io::Sequence& gt, const EvalOptions& options,
              EvalResult& result);
void scoreOdometry(const std::optional<PredPoses>& poses, const io::Sequence& gt,
                   EvalResult& result);
void scoreMaps(const std::filesystem::path& pred, const io::Sequence& gt,
               const std::optional<PredPoses>& poses, const std::optional<PredPoses>& deskew,
               const EvalOptions& options, EvalResult& result);
void scoreDensity(const std::filesystem::path& pred, const io::Sequence& gt,
                  const std::optional<PredPoses>& deskew, const EvalOptions& options,
                  EvalResult& result);
void scoreBoxes(const std::filesystem::path& pred, const io::Sequence& gt,
                const std::optional<PredPoses>& poses, const EvalOptions& options,
                EvalResult& result);
void scoreDepth(const std::filesystem::path& pred, const io::Sequence& gt,
                const EvalOptions& options, EvalResult& result);

}  // namespace unilips::scoring::detail
