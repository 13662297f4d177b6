// The whole ensemble on a synthetic 60 x 40 frame of flat colours, with fixture models whose
// outputs are known, checking each decision of §3.2:
//   A (x 0..19, red car with an orange 6 x 8 corner): proposals car, truck (closed-set) + tree
//     (captioner); the image-text scorer ranks truck above car (its text table says so) and
//     top-k = 2 drops tree; the per-pixel vote then picks car (752 pixels against 48);
//   B (x 20..29 green, 30..39 brown): closed-set vegetation, building, terrain + captioner trunk,
//   car;
//     the shortlist is vegetation, trunk (equal scores: proposal order); the vote
//     ties 400 / 400 and goes to the higher-ranked vegetation;
//   C (x 40..59, y 0..19, grey): road, sidewalk (closed-set) + trunk, sky -> road;
//   D (x 40..59, y 20..39, blue): in no mask: the closed-set vote, sidewalk from 2 of 3.
#include <gtest/gtest.h>

#include <fstream>

#include "fixtures.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/fseg/ensemble.hpp"
#include "unilips/fseg/loader.hpp"

using namespace unilips;
using namespace unilips::fseg;
using fseg::fixtures::Palette;
namespace lbl = core::label;

namespace {

const std::array<float, 3> kRed{220, 20, 20}, kOrange{230, 120, 20}, kGreen{20, 180, 20},
    kBrown{120, 70, 30}, kGrey{110, 110, 110}, kBlue{40, 60, 230};

cv::Mat frameBgr() {
  auto bgr = [](const std::array<float, 3>& c) { return cv::Scalar(c[2], c[1], c[0]); };
  cv::Mat img(40, 60, CV_8UC3, bgr(kRed));
  img(cv::Rect(0, 0, 6, 8)).setTo(bgr(kOrange));
  img(cv::Rect(20, 0, 10, 40)).setTo(bgr(kGreen));
  img(cv::Rect(30, 0, 10, 40)).setTo(bgr(kBrown));
  img(cv::Rect(40, 0, 20, 20)).setTo(bgr(kGrey));
  img(cv::Rect(40, 20, 20, 20)).setTo(bgr(kBlue));
  return img;
}

// Vocabulary rows: 0 sky, 1 car, 2 truck, 3 vegetation, 4 trunk, 5 road, 6 building, 7 terrain,
// 8 sidewalk.
const std::vector<std::string> kWords{"sky",  "car",      "truck", "tree",    "trunk",
                                      "road", "building", "grass", "sidewalk"};
const std::vector<const char*> kClassNames{
    "unlabeled", "car", "truck", "vegetation", "trunk", "road", "building", "terrain", "sidewalk"};

Palette palette(std::initializer_list<int64_t> red_orange_green_brown_grey_blue) {
  Palette p;
  auto v = red_orange_green_brown_grey_blue.begin();
  for (const auto& c : {kRed, kOrange, kGreen, kBrown, kGrey, kBlue}) p.add(c, *v++);
  return p;
}

void writeTable(const std::filesystem::path& path, std::initializer_list<const char*> targets) {
  std::ofstream out(path);
  out << "classes:\n";
  int id = 0;
  for (const char* t : targets) out << "  - {id: " << id++ << ", semantickitti: " << t << "}\n";
}

EnsembleFiles writeFiles(const std::filesystem::path& dir) {
  {
    std::ofstream v(dir / "vocabulary.yaml");
    v << "classes:\n";
    for (std::size_t i = 0; i < kWords.size(); ++i)
      v << "  - {semantickitti: " << kClassNames[i] << ", prompt: " << kWords[i] << ", words: ["
        << kWords[i] << "]}\n";
  }
  // Mask clusters: red+orange, green+brown, grey; blue is in no mask.
  Palette masks;
  for (const auto& [c, v] : std::vector<std::pair<std::array<float, 3>, int64_t>>{
           {kRed, 0}, {kOrange, 0}, {kGreen, 1}, {kBrown, 1}, {kGrey, 2}})
    masks.add(c, v);
  fixtures::saveMaskGenerator(dir / "masks.pt", masks, 0.1f, 3, 1, 1);
  // Segmenter class ids per colour (red, orange, green, brown, grey, blue) and their tables.
  fixtures::saveSegmenter(dir / "s1.pt", palette({0, 0, 1, 1, 2, 3}));
  writeTable(dir / "t1.yaml", {"car", "vegetation", "road", "0", "truck"});
  fixtures::saveSegmenter(dir / "s2.pt", palette({0, 0, 1, 1, 2, 4}), true, 5);  // logits
  writeTable(dir / "t2.yaml", {"truck", "building", "road", "vegetation", "sidewalk"});
  fixtures::saveSegmenter(dir / "s3.pt", palette({0, 0, 1, 1, 2, 2}));
  writeTable(dir / "t3.yaml", {"car", "terrain", "sidewalk"});
  // Captioner, scorers: colour -> vocabulary row.
  const Palette rows = palette({1, 2, 3, 4, 5, 0});
  fixtures::saveCaptioner(dir / "cap.pt", rows, kWords, 0.1f);
  fixtures::saveImageTextScorer(dir / "clip.pt", rows, 9);
  fixtures::savePixelScorer(dir / "clipseg.pt", rows, 9);
  // CLIP's text table: identity, except car = 0.3 car + 1 truck, truck = 1 car, so that a
  // mostly-red crop scores truck above car.
  cv::Mat clip_text = cv::Mat::eye(9, 9, CV_32FC1);
  clip_text.row(1).setTo(0), clip_text.row(2).setTo(0);
  clip_text.at<float>(1, 1) = 0.3f, clip_text.at<float>(1, 2) = 1.f,
                         clip_text.at<float>(2, 1) = 1.f;
  fixtures::saveTensor(dir / "clip_text.pt", clip_text);
  fixtures::saveTensor(dir / "clipseg_text.pt", cv::Mat::eye(9, 9, CV_32FC1));
  EnsembleFiles f;
  f.mask_generator = dir / "masks.pt";
  f.closed_set = {{dir / "s1.pt", dir / "t1.yaml"},
                  {dir / "s2.pt", dir / "t2.yaml"},
                  {dir / "s3.pt", dir / "t3.yaml"}};
  f.captioner = dir / "cap.pt";
  f.image_text_scorer = dir / "clip.pt";
  f.text_embeddings = dir / "clip_text.pt";
  f.pixel_scorer = dir / "clipseg.pt";
  f.pixel_text_embeddings = dir / "clipseg_text.pt";
  f.vocabulary = dir / "vocabulary.yaml";
  return f;
}

using V = std::vector<uint16_t>;

}  // namespace

TEST(Ensemble, EachDecisionOnASyntheticFrame) {
  const auto dir = fixtures::tempDir("ensemble");
  EnsembleConfig config;
  config.top_k = 2;
  config.min_mask_pixels = 16;
  const Ensemble ensemble = loadEnsemble(writeFiles(dir), config);
  const Segmentation s = ensemble.segmentDetailed(frameBgr());
  ASSERT_EQ(s.labels.type(), CV_16UC1);
  ASSERT_EQ(s.labels.size(), cv::Size(60, 40));
  ASSERT_EQ(s.masks.size(), 3u);

  const MaskDecision& a = s.masks[0];
  EXPECT_EQ(a.box, cv::Rect(0, 0, 20, 40));
  EXPECT_EQ(a.pixels, 800);
  EXPECT_EQ(a.proposals, (V{lbl::kCar, lbl::kTruck, lbl::kVegetation}));
  EXPECT_EQ(a.shortlist, (V{lbl::kTruck, lbl::kCar}));  // re-ranked, top-2
  EXPECT_EQ(a.votes, (std::vector<int>{48, 752}));
  EXPECT_EQ(a.label, lbl::kCar);  // the vote overrules the ranking

  const MaskDecision& b = s.masks[1];
  EXPECT_EQ(b.proposals,
            (V{lbl::kVegetation, lbl::kBuilding, lbl::kTerrain, lbl::kTrunk, lbl::kCar}));
  EXPECT_EQ(b.shortlist, (V{lbl::kVegetation, lbl::kTrunk}));
  EXPECT_EQ(b.votes, (std::vector<int>{400, 400}));
  EXPECT_EQ(b.label, lbl::kVegetation);  // tie -> the higher-ranked entry

  const MaskDecision& c = s.masks[2];
  EXPECT_EQ(c.proposals, (V{lbl::kRoad, lbl::kSidewalk, lbl::kTrunk, lbl::kUnlabeled}));
  EXPECT_EQ(c.shortlist, (V{lbl::kRoad, lbl::kSidewalk}));
  EXPECT_EQ(c.label, lbl::kRoad);

  // Final map: every mask pixel takes its mask's label, the blue block the closed-set vote.
  auto count = [&](cv::Rect r, uint16_t id) { return cv::countNonZero(s.labels(r) == id); };
  EXPECT_EQ(count(cv::Rect(0, 0, 20, 40), lbl::kCar), 800);
  EXPECT_EQ(count(cv::Rect(20, 0, 20, 40), lbl::kVegetation), 800);
  EXPECT_EQ(count(cv::Rect(40, 0, 20, 20), lbl::kRoad), 400);
  EXPECT_EQ(count(cv::Rect(40, 20, 20, 20), lbl::kSidewalk), 400);
  EXPECT_EQ(cv::countNonZero(s.owner(cv::Rect(40, 20, 20, 20)) >= 0), 0);
  EXPECT_EQ(cv::countNonZero(ensemble.segment(frameBgr()) != s.labels), 0);  // deterministic
}

TEST(Ensemble, OptionalRolesDegradeAsDocumented) {
  const auto dir = fixtures::tempDir("ensemble_min");
  auto files = writeFiles(dir);
  files.captioner.clear();
  files.image_text_scorer.clear();
  files.pixel_scorer.clear();
  EnsembleConfig config;
  config.top_k = 2;
  const Segmentation s = loadEnsemble(files, config).segmentDetailed(frameBgr());
  ASSERT_EQ(s.masks.size(), 3u);
  // No captioner: closed-set proposals only; no scorers: the first proposal labels the mask.
  EXPECT_EQ(s.masks[0].proposals, (V{lbl::kCar, lbl::kTruck}));
  EXPECT_EQ(s.masks[0].label, lbl::kCar);
  EXPECT_EQ(s.masks[1].shortlist, (V{lbl::kVegetation, lbl::kBuilding}));
  EXPECT_EQ(s.masks[1].label, lbl::kVegetation);
  EXPECT_TRUE(s.masks[1].votes.empty());
  EXPECT_THROW(loadEnsemble(files, config).segment(cv::Mat(4, 4, CV_8UC1)), std::invalid_argument);
}
