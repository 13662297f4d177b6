// The image branch on a simulated drive: lifted labels scored against the per-point ground
// truth with and without the occlusion mask, and the points the mask drops checked against the
// ground-truth depth image (a truly hidden point lies behind a nearer surface).
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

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

struct Scored {
  double miou_with = 0, miou_without = 0;
  std::size_t inside = 0, dropped = 0, hidden = 0;  // dropped: inside the true image
  double hiddenPct() const { return dropped ? 100.0 * hidden / dropped : 0; }
};

// Lifts the drive with exact poses (the test isolates the lifting) and checks every dropped
// point against the ground-truth depth rendered by the true camera (the log's calibration is
// off by the simulated calibration error): truly hidden = the true camera sees a surface at
// least 0.3 m nearer along the point's ray.
Scored liftAndScore(const Drive& d, const pipeline::ImageStageConfig& config) {
  const auto seq = io::openSequence(d.dir);
  const auto poses = *seq->referencePoses();
  std::vector<std::vector<Eigen::Vector3f>> scans;
  for (std::size_t i = 0; i < seq->numFrames(); ++i)
    scans.push_back(pipeline::deskewedScan(*seq, i, poses).xyz);
  const pipeline::ImageStageResult r =
      pipeline::runImageStage(*seq, core::InMemoryScans(scans), poses, config);
  EXPECT_TRUE(r.ran && r.has_scores);
  Scored s;
  s.miou_with = eval::computeIoU(r.with_mask).miou_pct;
  s.miou_without = eval::computeIoU(r.without_mask).miou_pct;
  s.inside = r.points_inside;
  const core::Camera truth = sim::perturbedCamera(sim::rigCamera(), d.config.world.seed,
                                                  d.config.calib_error_deg, d.config.calib_error_m);
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    const std::string name = seq->frameName(i) + ".png";
    const cv::Mat gt_depth = io::readDepthPng(d.dir / "gt" / "depth_image_02" / name);
    const cv::Mat maps = io::readLabelPng(d.dir / "seg2d" / "image_02" / name);
    const image::LiftResult lifted = pipeline::liftFrame(*seq, i, scans[i], {maps}, poses, config);
    const Eigen::Isometry3d T_exposure_scan = pipeline::exposureFromScan(*seq, 0, i, poses);
    for (std::size_t k = 0; k < scans[i].size(); ++k) {
      if (lifted.view[k] != image::PointView::kOccluded) continue;
      const auto px = truth.project(T_exposure_scan * scans[i][k].cast<double>());
      if (!px) continue;  // dropped near the border, outside the true image
      ++s.dropped;
      const float gt = gt_depth.at<float>(static_cast<int>(px->v), static_cast<int>(px->u));
      s.hidden += gt > 0 && gt < px->depth - 0.3;
    }
  }
  std::printf(
      "lifted mIoU %.2f with the mask, %.2f without; %zu of %zu dropped, %.1f %% of them "
      "hidden in the ground truth\n",
      s.miou_with, s.miou_without, s.dropped, s.inside, s.hiddenPct());
  return s;
}

TEST(ImageStage, OcclusionMaskRaisesLiftedMiouAndDropsTrulyHiddenPoints) {
  const Drive& d = simulatedDrive();
  pipeline::ImageStageConfig config;  // labels2d auto: the simulator's segmenter maps
  const Scored ours = liftAndScore(d, config);
  EXPECT_GT(ours.miou_with, ours.miou_without + 0.3);  // measured: 42.91 vs 42.32
  EXPECT_GT(ours.miou_with, 40.0);  // the simulated segmenter's pixel mIoU is ~60 %
  ASSERT_GT(ours.dropped, 500u);
  EXPECT_GE(ours.hiddenPct(), 80.0);  // measured: 82.9 %

  // The paper's rule as the paper gives it (5 x 5 window, constant 0.5 m margin) also raises
  // the mIoU, but most of what it drops is visible: surfaces at a grazing angle.
  config.lifting.rule = image::VisibilityRule::kPaper;
  config.lifting.neighbourhood_half_width_px = config.lifting.neighbourhood_half_height_px = 2;
  config.lifting.visibility_margin_per_m = 0;
  const Scored paper = liftAndScore(d, config);
  EXPECT_GT(paper.miou_with, paper.miou_without);  // measured: 42.70 vs 42.32
  EXPECT_LT(paper.hiddenPct(), 60.0);              // measured: 38.5 %
  EXPECT_GT(ours.miou_with, paper.miou_with);
}

TEST(ImageStage, NoLabelSourceSkipsTheStage) {
  const Drive& d = simulatedDrive();
  const auto seq = io::openSequence(d.dir);
  pipeline::ImageStageConfig config;
  config.labels.source = "none";
  const auto r =
      pipeline::runImageStage(*seq, core::InMemoryScans(), *seq->referencePoses(), config);
  EXPECT_FALSE(r.ran);
  config.labels.source = "folder";  // without a folder
  EXPECT_THROW(pipeline::runImageStage(*seq, core::InMemoryScans(), *seq->referencePoses(), config),
               std::invalid_argument);
  config.labels.folder = d.dir / "no_such_folder";
  EXPECT_THROW(pipeline::runImageStage(*seq, core::InMemoryScans(), *seq->referencePoses(), config),
               io::InputError);
  config.labels.source = "magic";
  EXPECT_THROW(pipeline::runImageStage(*seq, core::InMemoryScans(), *seq->referencePoses(), config),
               std::invalid_argument);
}

// Label maps from another tool in another label space: 8-bit Cityscapes train ids, mapped by
// the shipped table. A map of the wrong size is an error naming the file.
TEST(ImageStage, FolderSourceMapsForeignLabelSpaces) {
  const Drive& d = simulatedDrive();
  const auto seq = io::openSequence(d.dir);
  const auto poses = *seq->referencePoses();
  const fs::path folder = d.dir.string() + "_cityscapes";
  fs::create_directories(folder / "image_02");
  const core::Camera& cam = seq->cameras()[0];
  for (std::size_t i = 0; i < 2; ++i) {
    cv::Mat ids(cam.height, cam.width, CV_8UC1, cv::Scalar(13));  // Cityscapes "car"
    ids.rowRange(0, cam.height / 2).setTo(8);                     // "vegetation"
    cv::imwrite((folder / "image_02" / (seq->frameName(i) + ".png")).string(), ids);
  }
  std::vector<std::vector<Eigen::Vector3f>> scans;
  for (std::size_t i = 0; i < seq->numFrames(); ++i)
    scans.push_back(pipeline::deskewedScan(*seq, i, poses).xyz);
  pipeline::ImageStageConfig config;
  config.labels.source = "folder";
  config.labels.folder = folder;
  config.labels.table = fs::path(UNILIPS_CONFIG_DIR) / "label_tables/cityscapes.yaml";
  const auto r = pipeline::runImageStage(*seq, core::InMemoryScans(scans), poses, config);
  ASSERT_TRUE(r.ran);
  EXPECT_EQ(r.frames_without_maps, seq->numFrames() - 2);  // only two frames have maps
  std::size_t labelled = 0;
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    const Eigen::Isometry3d T = pipeline::exposureFromScan(*seq, 0, i, poses);
    const std::vector<uint16_t> lifted = r.lifted.get(i);
    for (std::size_t k = 0; k < scans[i].size(); ++k) {
      if (!lifted[k]) continue;
      ASSERT_LT(i, 2u);
      const auto px = cam.project(T * scans[i][k].cast<double>(), 0.5);
      ASSERT_TRUE(px.has_value());
      ASSERT_EQ(lifted[k], px->v < cam.height / 2 ? 70 : 10);
      ++labelled;
    }
  }
  EXPECT_GT(labelled, 20000u);

  cv::imwrite((folder / "image_02" / (seq->frameName(0) + ".png")).string(),
              cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
  try {
    pipeline::runImageStage(*seq, core::InMemoryScans(scans), poses, config);
    FAIL() << "expected InputError";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), folder / "image_02" / (seq->frameName(0) + ".png"));
  }
  fs::remove_all(folder);
}
