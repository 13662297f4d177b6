// The 3 real SemanticKITTI frames of sequence 00 (../shared/data, read in place): the truth as
// the prediction scores 100 % mIoU; one class predicted as another gives the hand-computed IoU.
#include <gtest/gtest.h>

#include <array>
#include <set>

#include "fixtures.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/eval/semantic.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/scoring/evaluate.hpp"

namespace unilips::scoring::test {
namespace {
namespace fs = std::filesystem;

fs::path sequence00() {
  return fs::path(UNILIPS_DATA_DIR) / "semantickitti" / "sequences" / "00";
}

TEST(SemanticKitti, TruthAsPredictionScores100) {
  // The sequence folder itself as the prediction: its labels/ are read as predictions.
  const EvalResult r = evaluateFolder(sequence00(), sequence00());
  ASSERT_EQ(r.products.size(), 1u);  // only semantics: poses.txt is not under poses/
  EXPECT_EQ(r.products[0].frames, 3);
  const auto m = r.metrics();
  EXPECT_DOUBLE_EQ(m.at("semantics.miou"), 100.0);
  EXPECT_DOUBLE_EQ(m.at("semantics.classes11_miou"), 100.0);
  EXPECT_DOUBLE_EQ(m.at("semantics.cat_miou"), 100.0);
  EXPECT_GT(m.at("semantics.points"), 300000.0);
}

TEST(SemanticKitti, VegetationPredictedAsTerrain) {
  // Written in the SemanticKITTI submission layout sequences/00/predictions/.
  const auto seq = io::openSequence(sequence00());
  const fs::path pred = freshDir("skitti_pred");
  const fs::path dir = pred / "sequences" / "00" / "predictions";
  // Hand computation from the counts n_c of labelled points per training class (learning_map):
  // every vegetation point (class 15) predicted terrain (raw 72, class 17), all else right:
  //   IoU_vegetation = 0; IoU_terrain = n_terrain / (n_terrain + n_vegetation);
  //   IoU = 100 for the other K - 2 classes present; mIoU = (100 (K - 2) + IoU_terrain) / K.
  constexpr int kVegetation = 15, kTerrain = 17;
  std::array<int64_t, eval::kNumTrainClasses> n{};
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    std::vector<uint32_t> words = *seq->labels(i);
    for (uint32_t& w : words) {
      const int c = eval::learningMap(core::semanticOf(w));
      ++n[c];
      if (c == kVegetation) w = core::label::kTerrain;
    }
    writeLabelFile(dir / (seq->frameName(i) + ".label"), words);
  }
  int K = 0;
  for (int c = 1; c < eval::kNumTrainClasses; ++c) K += n[c] > 0;
  ASSERT_GT(n[kVegetation], 1000);
  ASSERT_GT(n[kTerrain], 1000);
  const double iou_terrain =
      100.0 * static_cast<double>(n[kTerrain]) / static_cast<double>(n[kTerrain] + n[kVegetation]);

  const EvalResult r = evaluateFolder(pred, sequence00());
  EXPECT_EQ(r.products.at(0).source, dir);
  const auto m = r.metrics();
  EXPECT_NEAR(m.at("semantics.iou.vegetation"), 0.0, 1e-12);
  EXPECT_NEAR(m.at("semantics.iou.terrain"), iou_terrain, 1e-9);
  EXPECT_NEAR(m.at("semantics.miou"), (100.0 * (K - 2) + iou_terrain) / K, 1e-9);
  fs::remove_all(pred);
}

}  // namespace
}  // namespace unilips::scoring::test
