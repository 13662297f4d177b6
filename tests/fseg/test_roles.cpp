// Each role's TorchScript wrapper on fixture modules: outputs follow the contract, label tables
// map class ids, and outputs that break the contract raise ContractError naming the role.
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/fseg/captioner.hpp"
#include "unilips/fseg/closed_set_segmenter.hpp"
#include "unilips/fseg/image_text_scorer.hpp"
#include "unilips/fseg/loader.hpp"
#include "unilips/fseg/mask_generator.hpp"
#include "unilips/fseg/pixel_scorer.hpp"

using namespace unilips;
using namespace unilips::fseg;
using fseg::fixtures::Palette;
namespace lbl = core::label;

namespace {
const cv::Vec3b kRed(220, 20, 20), kGreen(20, 180, 20), kBlue(40, 60, 230);  // RGB
Palette rgbPalette() {
  Palette p;
  p.add({220, 20, 20}, 0);
  p.add({20, 180, 20}, 1);
  p.add({40, 60, 230}, 2);
  return p;
}
// 6 x 4 image: red left 3 columns, green right 3 columns, bottom-right pixel blue.
cv::Mat image() {
  cv::Mat rgb(4, 6, CV_8UC3, kRed);
  rgb(cv::Rect(3, 0, 3, 4)).setTo(kGreen);
  rgb.at<cv::Vec3b>(3, 5) = kBlue;
  return rgb;
}
core::LabelTable table() {
  return core::LabelTable("t", {{0, "red", lbl::kCar}, {1, "green", lbl::kVegetation}}, 0);
}
}  // namespace

TEST(Roles, ClosedSetIdsOrLogitsThenLabelTable) {
  const auto dir = fixtures::tempDir("roles_seg");
  fixtures::saveSegmenter(dir / "ids.pt", rgbPalette());
  fixtures::saveSegmenter(dir / "logits.pt", rgbPalette(), true, 3);
  for (const char* f : {"ids.pt", "logits.pt"}) {
    ClosedSetSegmenter s(loadScriptModule(dir / f), table());
    const cv::Mat ids = s.classIds(image());
    ASSERT_EQ(ids.type(), CV_32SC1);
    EXPECT_EQ(ids.at<int>(0, 0), 0) << f;
    EXPECT_EQ(ids.at<int>(0, 4), 1) << f;
    EXPECT_EQ(ids.at<int>(3, 5), 2) << f;
    const cv::Mat sk = s.toSemanticKitti(ids);
    EXPECT_EQ(sk.at<uint16_t>(0, 0), lbl::kCar);
    EXPECT_EQ(sk.at<uint16_t>(0, 4), lbl::kVegetation);
    EXPECT_EQ(sk.at<uint16_t>(3, 5), lbl::kUnlabeled);  // id 2 is not in the table: fallback
  }
}

TEST(Roles, MaskGeneratorCaptionerAndScorers) {
  const auto dir = fixtures::tempDir("roles_all");
  fixtures::saveMaskGenerator(dir / "masks.pt", rgbPalette(), 0.5f, 3, 1, 1);
  fixtures::saveCaptioner(dir / "cap.pt", rgbPalette(), {"car", "tree", "sky"}, 0.0f);
  fixtures::saveImageTextScorer(dir / "clip.pt", rgbPalette(), 4);
  fixtures::savePixelScorer(dir / "seg.pt", rgbPalette(), 4);
  const auto masks = MaskGenerator(loadScriptModule(dir / "masks.pt")).generate(image());
  ASSERT_EQ(masks.size(), 3u);
  EXPECT_EQ(cv::countNonZero(masks[0]), 12);
  EXPECT_EQ(cv::countNonZero(masks[1]), 11);
  EXPECT_EQ(masks[2].at<uint8_t>(3, 5), 1);
  EXPECT_EQ(Captioner(loadScriptModule(dir / "cap.pt")).caption(image()), "car, tree, sky");
  const auto e = ImageTextScorer(loadScriptModule(dir / "clip.pt")).embed(image());
  ASSERT_EQ(e.size(), 4u);
  EXPECT_FLOAT_EQ(e[0], 12.f / 24.f);
  EXPECT_FLOAT_EQ(e[3], 0.f);
  // Prompts: rows for vocabulary entries 2 (blue) and 1 (green).
  const cv::Mat text = (cv::Mat_<float>(2, 4) << 0, 0, 1, 0, 0, 1, 0, 0);
  const cv::Mat best = PixelScorer(loadScriptModule(dir / "seg.pt")).bestPrompt(image(), text);
  EXPECT_EQ(best.at<int>(3, 5), 0);  // blue
  EXPECT_EQ(best.at<int>(0, 4), 1);  // green
}

TEST(Roles, OutputsBreakingTheContractRaise) {
  const auto dir = fixtures::tempDir("roles_bad");
  fixtures::saveModule(dir / "flat.pt", R"JIT(
def forward(self, x: Tensor) -> Tensor:
    return torch.zeros([5])
)JIT");
  fixtures::saveModule(dir / "text.pt", R"JIT(
def forward(self, x: Tensor) -> int:
    return 3
)JIT");
  const auto flat = loadScriptModule(dir / "flat.pt");
  EXPECT_THROW(MaskGenerator(flat).generate(image()), ContractError);
  EXPECT_THROW(ClosedSetSegmenter(flat, table()).classIds(image()), ContractError);
  EXPECT_THROW(PixelScorer(flat).bestPrompt(image(), cv::Mat::ones(2, 4, CV_32FC1)), ContractError);
  EXPECT_THROW(Captioner(loadScriptModule(dir / "text.pt")).caption(image()), ContractError);
  try {
    MaskGenerator(flat).generate(image());
  } catch (const ContractError& e) {
    EXPECT_NE(std::string(e.what()).find("mask generator"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flat.pt"), std::string::npos) << e.what();
  }
}
