// The ensemble as the pipeline's label source: models named by files (as in the config's fseg:
// section) run on a simulated log's camera images, their maps written to seg2d/ and lifted.
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

TEST(EnsembleLabelSource, SegmentsTheLogsImagesWritesAndLiftsTheMaps) {
  const fs::path dir = fseg::fixtures::tempDir("label_source");
  sim::SimConfig sc;
  sc.frames = 3;
  sc.overwrite = true;
  sim::simulate(sc, dir / "drive");
  // Mask generator: one mask over the lower half. Closed-set segmenter (Cityscapes train ids):
  // building (2) above the middle row, road (0) below, sidewalk (1) in the lower left corner;
  // the mask takes its majority (road), pixels outside it the closed-set vote (building).
  fseg::fixtures::saveModule(dir / "masks.pt", R"JIT(
def forward(self, x: Tensor) -> Tensor:
    m = torch.zeros([1, x.size(2), x.size(3)])
    m[0, x.size(2) // 2:, :] = 1.0
    return m
)JIT");
  fseg::fixtures::saveModule(dir / "cityscapes.pt", R"JIT(
def forward(self, x: Tensor) -> Tensor:
    ids = torch.full([1, x.size(2), x.size(3)], 2.0).long()
    ids[0, x.size(2) // 2:, :] = 0
    ids[0, x.size(2) - 20:, 0:40] = 1
    return ids
)JIT");
  pipeline::ImageStageConfig config;
  config.labels.source = "ensemble";
  config.labels.ensemble_files.mask_generator = dir / "masks.pt";
  config.labels.ensemble_files.closed_set = {
      {dir / "cityscapes.pt", fs::path(UNILIPS_CONFIG_DIR) / "label_tables/cityscapes.yaml"}};
  config.labels.ensemble_files.vocabulary = fs::path(UNILIPS_CONFIG_DIR) / "fseg/vocabulary.yaml";
  config.labels.ensemble.num_threads = 1;
  config.labels.ensemble.mask_downsample = 1;

  const auto seq = io::openSequence(dir / "drive");
  const auto poses = *seq->referencePoses();
  std::vector<std::vector<Eigen::Vector3f>> scans;
  for (std::size_t i = 0; i < seq->numFrames(); ++i)
    scans.push_back(pipeline::deskewedScan(*seq, i, poses).xyz);
  const auto r =
      pipeline::runImageStage(*seq, core::InMemoryScans(scans), poses, config, {}, dir / "seg2d");
  ASSERT_TRUE(r.ran);
  EXPECT_EQ(r.source, "f_seg ensemble");

  const core::Camera& cam = seq->cameras()[0];
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    const cv::Mat map = io::readLabelPng(dir / "seg2d/image_02" / (seq->frameName(i) + ".png"));
    ASSERT_EQ(map.cols, cam.width);
    EXPECT_EQ(map.at<uint16_t>(10, 600), 50);              // building
    EXPECT_EQ(map.at<uint16_t>(cam.height - 5, 600), 40);  // road
    EXPECT_EQ(map.at<uint16_t>(cam.height - 5, 10), 40);   // in the mask: its majority wins
    std::size_t labelled = 0;
    const Eigen::Isometry3d T = pipeline::exposureFromScan(*seq, 0, i, poses);
    const std::vector<uint16_t> lifted = r.lifted.get(i);
    for (std::size_t k = 0; k < scans[i].size(); ++k) {
      if (!lifted[k]) continue;
      ++labelled;
      const auto px = cam.project(T * scans[i][k].cast<double>(), 0.5);
      ASSERT_TRUE(px.has_value());
      ASSERT_EQ(lifted[k], px->v < cam.height / 2 ? 50 : 40) << "frame " << i << " point " << k;
    }
    EXPECT_GT(labelled, 10000u);
  }
}

TEST(EnsembleLabelSource, BadModelFileIsAnInputErrorNamingIt) {
  const fs::path dir = fseg::fixtures::tempDir("label_source_bad");
  sim::SimConfig sc;
  sc.frames = 2;
  sc.overwrite = true;
  sim::simulate(sc, dir / "drive");
  const auto seq = io::openSequence(dir / "drive");
  pipeline::ImageStageConfig config;
  config.labels.source = "ensemble";
  config.labels.ensemble_files.mask_generator = dir / "missing.pt";
  config.labels.ensemble_files.closed_set = {
      {dir / "missing2.pt", fs::path(UNILIPS_CONFIG_DIR) / "label_tables/cityscapes.yaml"}};
  config.labels.ensemble_files.vocabulary = fs::path(UNILIPS_CONFIG_DIR) / "fseg/vocabulary.yaml";
  try {
    pipeline::runImageStage(*seq, core::InMemoryScans(), *seq->referencePoses(), config);
    FAIL() << "expected InputError";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}
