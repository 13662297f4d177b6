// Depth: KITTI depth PNGs of the prediction (dense/depth_<camera>/<frame>.png) against the log's
// ground-truth depth images, per ground-truth depth bin (pipeline/densify_stage.cpp: one
// evaluator over every camera and frame, per-image means).
#include <fmt/format.h>

#include <algorithm>

#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/scoring/products.hpp"

namespace unilips::scoring::detail {
namespace fs = std::filesystem;

void scoreDepth(const fs::path& pred, const io::Sequence& gt, const EvalOptions& options,
                EvalResult& result) {
  const fs::path dense = pred / "dense";
  std::vector<fs::path> dirs;
  std::error_code ec;
  if (fs::is_directory(dense, ec)) {
    for (const fs::directory_entry& e : fs::directory_iterator(dense)) {
      const std::string name = e.path().filename().string();
      if (e.is_directory() && name.starts_with("depth_")) dirs.push_back(e.path());
    }
  }
  std::sort(dirs.begin(), dirs.end());
  eval::DepthEvaluator evaluator(eval::DepthEvalConfig{options.depth_bin_edges_m, {}});
  for (const fs::path& dir : dirs) {
    const PredFiles files(dir, ".png");
    if (files.empty()) continue;
    ProductReport report{"depth", dir};
    const std::string camera = dir.filename().string().substr(6);  // after "depth_"
    std::optional<std::size_t> c;
    for (std::size_t k = 0; k < gt.cameras().size(); ++k)
      if (gt.cameras()[k].name == camera) c = k;
    if (!c) {
      addNote(report, "skipped: the log has no camera " + camera);
      result.products.push_back(report);
      continue;
    }
    const bool truth = forEachFrame(
        gt, files, options.allow_missing, report, [&](std::size_t i) { return gt.depth(*c, i); },
        [&](std::size_t, const fs::path& f, const cv::Mat& t) {
          const cv::Mat d = io::readDepthPng(f);
          if (d.size() != t.size()) {
            throw io::InputError(f, fmt::format("is {}x{} pixels but the ground-truth depth is "
                                                "{}x{}",
                                                d.cols, d.rows, t.cols, t.rows));
          }
          evaluator.add(t, d);
        });
    finish(report, truth, "the ground truth has no depth images of camera " + camera);
    if (report.scored)
      addNote(report, "pixels with ground truth and a predicted depth, binned by ground truth");
    result.products.push_back(report);
  }
  if (evaluator.imagesAdded() > 0) result.depth = evaluator.result();
}

}  // namespace unilips::scoring::detail
