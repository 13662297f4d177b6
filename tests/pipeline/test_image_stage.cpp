// The image branch on a simulated drive: lifted labels scored against the per-point ground
// truth with and without the occlusion mask, and the points the mask drops checked against the
// ground-truth depth image (a truly hidden point lies behind a nearer surface).
#include <gtest/gtest.h>

#include <filesystem>

#include "unilips/eval/semantic.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/sim/ground_truth.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

struct Drive {
  fs::path dir;
  sim::SimConfig config;
};

const Drive& simulatedDrive() {
  static const Drive d = [] {
    Drive d;
    d.dir = fs::temp_directory_path() / ("unilips_image_stage_" + std::to_string(::getpid()));
    d.config.frames = 16;
    d.config.world.seed = 4;
    d.config.overwrite = true;
    sim::simulate(d.config, d.dir);
    return d;
  }();
  return d;
}

}  // namespace

TEST(ImageStage, OcclusionMaskRaisesLiftedMiouAndDropsTrulyHiddenPoints) {
  const Drive& d = simulatedDrive();
  const auto seq = io::openSequence(d.dir);
  const auto poses = *seq->referencePoses();  // exact poses: the test isolates the lifting
  std::vector<std::vector<Eigen::Vector3f>> scans;
  for (std::size_t i = 0; i < seq->numFrames(); ++i)
    scans.push_back(pipeline::deskewedScan(*seq, i, poses).xyz);
  pipeline::ImageStageConfig config;  // labels2d auto: the simulator's segmenter maps
  const pipeline::ImageStageResult r = pipeline::runImageStage(*seq, scans, poses, config);
  ASSERT_TRUE(r.ran);
  ASSERT_TRUE(r.has_scores);
  const double with = eval::computeIoU(r.with_mask).miou_pct;
  const double without = eval::computeIoU(r.without_mask).miou_pct;
  std::printf("lifted mIoU %.2f with the occlusion mask, %.2f without; %zu of %zu dropped\n", with,
              without, r.points_occluded, r.points_inside);
  EXPECT_GT(with, without + 0.3);  // measured: 42.91 vs 42.32
  EXPECT_GT(with, 40.0);  // the simulated segmenter's pixel mIoU is ~60 %
  EXPECT_EQ(r.with_mask.total(), r.without_mask.total());  // the same points are scored

  // Every dropped point against the ground-truth depth rendered by the true camera (the log's
  // calibration is off by the simulated calibration error).
  const core::Camera truth = sim::perturbedCamera(sim::rigCamera(), d.config.world.seed,
                                                  d.config.calib_error_deg, d.config.calib_error_m);
  std::size_t dropped = 0, hidden = 0;
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    const cv::Mat gt_depth =
        io::readDepthPng(d.dir / "gt" / "depth_image_02" / (seq->frameName(i) + ".png"));
    const cv::Mat maps = io::readLabelPng(d.dir / "seg2d" / "image_02" / (seq->frameName(i) + ".png"));
    const image::LiftResult lifted = pipeline::liftFrame(*seq, i, scans[i], {maps}, poses, config);
    const Eigen::Isometry3d T_exposure_scan = pipeline::exposureFromScan(*seq, 0, i, poses);
    for (std::size_t k = 0; k < scans[i].size(); ++k) {
      if (lifted.view[k] != image::PointView::kOccluded) continue;
      const auto px = truth.project(T_exposure_scan * scans[i][k].cast<double>());
      if (!px) continue;  // dropped near the border, outside the true image
      ++dropped;
      const float gt = gt_depth.at<float>(static_cast<int>(px->v), static_cast<int>(px->u));
      // Truly hidden: the true camera sees a surface at least 0.3 m nearer along this ray.
      hidden += gt > 0 && gt < px->depth - 0.3;
    }
  }
  ASSERT_GT(dropped, 500u);
  const double hidden_pct = 100.0 * static_cast<double>(hidden) / static_cast<double>(dropped);
  std::printf("%.1f %% of %zu dropped points are hidden in the ground truth\n", hidden_pct, dropped);
  EXPECT_GE(hidden_pct, 80.0);  // measured: 82.9 %
}

TEST(ImageStage, NoLabelSourceSkipsTheStage) {
  const Drive& d = simulatedDrive();
  const auto seq = io::openSequence(d.dir);
  pipeline::ImageStageConfig config;
  config.labels.source = "none";
  const auto r = pipeline::runImageStage(*seq, {}, *seq->referencePoses(), config);
  EXPECT_FALSE(r.ran);
  config.labels.source = "folder";  // without a folder
  EXPECT_THROW(pipeline::runImageStage(*seq, {}, *seq->referencePoses(), config),
               std::invalid_argument);
  config.labels.folder = d.dir / "no_such_folder";
  EXPECT_THROW(pipeline::runImageStage(*seq, {}, *seq->referencePoses(), config), io::InputError);
  config.labels.source = "magic";
  EXPECT_THROW(pipeline::runImageStage(*seq, {}, *seq->referencePoses(), config),
               std::invalid_argument);
}
