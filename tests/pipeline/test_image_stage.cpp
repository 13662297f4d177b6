// The image branch on a simulated drive: lifted labels scored against the per-point ground
// truth with and without the occlusion mask, and the points the mask drops checked against the
// ground-truth depth image (a truly hidden point lies behind a nearer surface).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <system_error>
#include <thread>

#include "unilips/eval/semantic.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/pipeline/label_source.hpp"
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

// Removes a folder when the test program ends.
struct Cleanup {
  fs::path dir;
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// Simulated once per test program, removed at exit (the cleanup is made after the drive, so it
// is destroyed before it).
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
  static const Cleanup cleanup{d.dir};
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

// The ensemble comes from the f_seg plugin: a plugin that is missing, or a file that is not one,
// is an error naming what was tried (the plugin loading itself: tests/fseg/test_label_source).
TEST(ImageStage, AnEnsembleWithoutItsPluginIsAnErrorNamingThePathTried) {
  const Drive& d = simulatedDrive();
  const auto seq = io::openSequence(d.dir);
  pipeline::LabelSourceConfig config;
  config.source = "ensemble";
  config.ensemble_files.mask_generator = d.dir / "masks.pt";
  config.ensemble_files.closed_set = {{d.dir / "closed.pt", d.dir / "table.yaml"}};
  config.ensemble_files.vocabulary = d.dir / "vocabulary.yaml";
  const fs::path missing = d.dir / "no_plugin.so", not_elf = d.dir / "not_a_plugin.so";
  { std::ofstream(not_elf) << "not a shared object"; }
  const auto messageWith = [&](const fs::path& plugin) {
    ::setenv("UNILIPS_FSEG_PLUGIN", plugin.c_str(), 1);
    std::string message;
    try {
      pipeline::makeLabelSource(config, *seq);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    ::unsetenv("UNILIPS_FSEG_PLUGIN");
    return message;
  };
  const std::string m1 = messageWith(missing), m2 = messageWith(not_elf);
  EXPECT_NE(m1.find(missing.string() + ": not found"), std::string::npos) << m1;
  EXPECT_NE(m1.find("UNILIPS_FSEG_PLUGIN"), std::string::npos) << m1;
  EXPECT_NE(m2.find(not_elf.string() + ": "), std::string::npos) << m2;
  EXPECT_EQ(m2.find("not found"), std::string::npos) << m2;  // dlopen's reason instead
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

namespace {

// A label source that must be called one frame at a time (concurrent() false): counts how many
// calls overlap.
class OneAtATime final : public pipeline::LabelSource {
 public:
  explicit OneAtATime(const pipeline::LabelSource& inner) : inner_(inner) {}
  std::string describe() const override { return inner_.describe(); }
  cv::Mat labels(std::size_t camera, std::size_t frame) const override {
    const int now = ++active_;
    max_active = std::max(max_active.load(), now);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // room for an overlap
    cv::Mat m = inner_.labels(camera, frame);
    --active_;
    return m;
  }
  mutable std::atomic<int> max_active{0};

 private:
  const pipeline::LabelSource& inner_;
  mutable std::atomic<int> active_{0};
};

void expectSameMatrix(const eval::ConfusionMatrix& a, const eval::ConfusionMatrix& b) {
  for (int p = 0; p < eval::kNumTrainClasses; ++p)
    for (int g = 0; g < eval::kNumTrainClasses; ++g) ASSERT_EQ(a.at(p, g), b.at(p, g)) << p << g;
}

}  // namespace

// The stage lifts several frames at once; its results are those of a plain frame-by-frame loop
// over liftFrame (labels, in-view flags, counts, both confusion matrices), with frames without
// label maps and a skipped (empty) scan among them, and with a source that allows one call at a
// time (which the stage then gets).
TEST(ImageStage, FramesLiftedInParallelEqualAFrameByFrameLoop) {
  const Drive& d = simulatedDrive();
  const auto seq = io::openSequence(d.dir);
  const auto poses = *seq->referencePoses();
  const std::size_t n = seq->numFrames();
  std::vector<std::vector<Eigen::Vector3f>> scans;
  for (std::size_t i = 0; i < n; ++i) scans.push_back(pipeline::deskewedScan(*seq, i, poses).xyz);
  scans[5].clear();  // a frame the LiDAR branch skipped
  const fs::path folder = d.dir.string() + "_some_maps";
  fs::create_directories(folder / "image_02");
  for (std::size_t i = 0; i < n; ++i)
    if (i != 3 && i != 9) {
      const std::string name = seq->frameName(i) + ".png";
      fs::copy_file(d.dir / "seg2d" / "image_02" / name, folder / "image_02" / name,
                    fs::copy_options::overwrite_existing);
    }
  pipeline::ImageStageConfig config;
  config.labels.source = "folder";
  config.labels.folder = folder;
  const auto source = pipeline::makeLabelSource(config.labels, *seq);
  ASSERT_TRUE(source->concurrent());
  const core::InMemoryScans scan_source(scans);
  const auto r = pipeline::runImageStage(*seq, scan_source, poses, config, source.get());

  // The frame-by-frame reference, as the stage computed it before it ran frames in parallel.
  pipeline::ImageStageConfig no_mask = config;
  no_mask.lifting.occlusion_mask = false;
  std::size_t inside = 0, occluded = 0, labelled = 0, without_maps = 0;
  eval::ConfusionMatrix with_mask, without_mask;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Mat map = source->labels(0, i);
    without_maps += map.empty();
    if (map.empty() || scans[i].empty()) {
      EXPECT_EQ(r.lifted.get(i), std::vector<uint16_t>(scans[i].size(), 0)) << i;
      EXPECT_EQ(r.in_view.get(i), std::vector<uint8_t>(scans[i].size(), 0)) << i;
      continue;
    }
    const image::LiftResult lifted = pipeline::liftFrame(*seq, i, scans[i], {map}, poses, config);
    const image::LiftResult raw = pipeline::liftFrame(*seq, i, scans[i], {map}, poses, no_mask);
    inside += lifted.inside;
    occluded += lifted.occluded;
    std::vector<uint8_t> in_view(scans[i].size());
    const auto gt = seq->labels(i);
    ASSERT_TRUE(gt && gt->size() == scans[i].size());
    for (std::size_t k = 0; k < scans[i].size(); ++k) {
      labelled += lifted.labels[k] != 0;
      in_view[k] = lifted.view[k] != image::PointView::kOutside;
      if (!in_view[k]) continue;
      with_mask.add(lifted.labels[k], static_cast<uint16_t>((*gt)[k] & 0xFFFFu));
      without_mask.add(raw.labels[k], static_cast<uint16_t>((*gt)[k] & 0xFFFFu));
    }
    ASSERT_EQ(r.lifted.get(i), lifted.labels) << i;
    ASSERT_EQ(r.in_view.get(i), in_view) << i;
  }
  EXPECT_EQ(r.frames_without_maps, 2u);
  EXPECT_EQ(without_maps, 2u);
  EXPECT_EQ(r.points_inside, inside);
  EXPECT_EQ(r.points_occluded, occluded);
  EXPECT_EQ(r.points_labelled, labelled);
  EXPECT_GT(occluded, 0u);
  ASSERT_TRUE(r.has_scores);
  expectSameMatrix(r.with_mask, with_mask);
  expectSameMatrix(r.without_mask, without_mask);

  // A source that is not safe from several threads is called one frame at a time.
  const OneAtATime serial(*source);
  const auto s = pipeline::runImageStage(*seq, scan_source, poses, config, &serial);
  EXPECT_EQ(serial.max_active.load(), 1);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(s.lifted.get(i), r.lifted.get(i)) << i;
  EXPECT_EQ(s.points_labelled, r.points_labelled);
  fs::remove_all(folder);
}

// Two unreadable maps among the frames in flight: the error is the first one in frame order,
// whichever frame's task failed first.
TEST(ImageStage, TheFirstBadFrameInFrameOrderIsReported) {
  const Drive& d = simulatedDrive();
  const auto seq = io::openSequence(d.dir);
  const auto poses = *seq->referencePoses();
  const fs::path folder = d.dir.string() + "_bad_maps";
  fs::create_directories(folder / "image_02");
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    const fs::path to = folder / "image_02" / (seq->frameName(i) + ".png");
    if (i == 2 || i == 5)
      cv::imwrite(to.string(), cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));  // wrong size
    else
      fs::copy_file(d.dir / "seg2d" / "image_02" / to.filename(), to,
                    fs::copy_options::overwrite_existing);
  }
  std::vector<std::vector<Eigen::Vector3f>> scans;
  for (std::size_t i = 0; i < seq->numFrames(); ++i)
    scans.push_back(pipeline::deskewedScan(*seq, i, poses).xyz);
  pipeline::ImageStageConfig config;
  config.labels.source = "folder";
  config.labels.folder = folder;
  for (int run = 0; run < 3; ++run) try {
      pipeline::runImageStage(*seq, core::InMemoryScans(scans), poses, config);
      FAIL() << "expected InputError";
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.path(), folder / "image_02" / (seq->frameName(2) + ".png"));
    }
  fs::remove_all(folder);
}
