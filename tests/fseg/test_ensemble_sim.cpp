// End to end: the ensemble on frames rendered by the simulator, with fixture models that segment
// by colour (the simulator shades each class's material albedo, camera_render.cpp), scored
// against the rendered ground truth with the SemanticKITTI pixel mIoU.
//
// Fixtures: an "oracle" colour palette (every class's albedo at a few shading levels) drives the
// captioner, the image-text scorer and the per-pixel scorer; the mask generator cuts the frame
// into (nearest palette entry, 6 x 3 tile) regions; three closed-set segmenters each know only
// part of the palette, in the label spaces of the shipped tables (Cityscapes, ADE20K, COCO), so
// each misses classes (none knows trunk: only the captioner proposes it). The ensemble must
// therefore beat its best single segmenter, which checks that stacking, re-ranking and voting
// combine what the roles know.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>

#include "fixtures.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/eval/semantic.hpp"
#include "unilips/fseg/loader.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
using namespace unilips::fseg;
using fseg::fixtures::Palette;
namespace fs = std::filesystem;
namespace lbl = core::label;

namespace {

// Measured on the 3 first frames of the default urban drive, images at 1/3 size (414 x 125):
// closed-set singles 24.7 / 14.4 / 16.9 %, the colour oracle (per-pixel scorer over the whole
// vocabulary) 33.3 %, the ensemble 27.3 %. The fixtures' colour model is weak on the grey
// classes, so the threshold is low; the point is the comparison with the singles.
constexpr double kMinEnsembleMiou = 22.0;

struct ClassColour {
  uint16_t id;
  std::array<float, 3> albedo;  // RGB 0..1 (src/unilips/sim/actors.cpp materials)
  bool ground;                  // flat ground: one shading level (sun from above)
};

const std::vector<ClassColour> kColours = {
    {lbl::kRoad, {0.25f, 0.25f, 0.27f}, true},      {lbl::kRoad, {0.9f, 0.9f, 0.85f}, true},
    {lbl::kSidewalk, {0.6f, 0.58f, 0.55f}, true},   {lbl::kTerrain, {0.45f, 0.5f, 0.3f}, false},
    {lbl::kBuilding, {0.7f, 0.55f, 0.45f}, false},  {lbl::kVegetation, {0.2f, 0.45f, 0.15f}, false},
    {lbl::kTrunk, {0.35f, 0.25f, 0.15f}, false},    {lbl::kPole, {0.55f, 0.55f, 0.6f}, false},
    {lbl::kTrafficSign, {0.9f, 0.9f, 0.9f}, false}, {lbl::kCar, {0.6f, 0.08f, 0.08f}, false},
    {lbl::kCar, {0.1f, 0.2f, 0.5f}, false},         {lbl::kCar, {0.1f, 0.1f, 0.1f}, false},
    {lbl::kCar, {0.8f, 0.7f, 0.3f}, false},         {lbl::kPerson, {0.3f, 0.3f, 0.5f}, false},
};
const std::array<float, 3> kSky{170.f / 255, 205.f / 255, 235.f / 255};

const std::map<uint16_t, const char*> kWord = {
    {lbl::kUnlabeled, "sky"}, {lbl::kRoad, "road"},         {lbl::kSidewalk, "sidewalk"},
    {lbl::kTerrain, "grass"}, {lbl::kBuilding, "building"}, {lbl::kVegetation, "tree"},
    {lbl::kTrunk, "trunk"},   {lbl::kPole, "pole"},         {lbl::kTrafficSign, "sign"},
    {lbl::kCar, "car"},       {lbl::kPerson, "person"}};

// Palette over kColours at the usual shading levels; value(class id) gives each entry's value,
// entries whose value is < 0 are left out.
template <typename F>
Palette palette(F&& value) {
  Palette p;
  auto add = [&](std::array<float, 3> a, float shade, int64_t v) {
    if (v >= 0) p.add({255 * a[0] * shade, 255 * a[1] * shade, 255 * a[2] * shade}, v);
  };
  for (const auto& c : kColours) {
    const int64_t v = value(c.id);
    if (c.ground) {
      add(c.albedo, 0.91f, v);
    } else {
      for (float s : {0.45f, 0.7f, 0.95f}) add(c.albedo, s, v);
    }
  }
  add(kSky, 1.f, value(lbl::kUnlabeled));
  return p;
}

// A closed-set segmenter that knows only the classes in `ids` (SemanticKITTI id -> its own id).
Palette partial(const std::map<uint16_t, int64_t>& ids) {
  return palette([&](uint16_t id) -> int64_t {
    const auto it = ids.find(id);
    return it == ids.end() ? -1 : it->second;
  });
}

struct Frames {
  std::vector<cv::Mat> bgr, gt;
};

const Frames& frames() {
  static const Frames f = [] {
    const fs::path dir = fixtures::tempDir("sim_frames");
    sim::SimConfig c;
    c.frames = 3;
    c.overwrite = true;
    sim::simulate(c, dir / "drive");
    Frames out;
    std::vector<fs::path> images;
    for (const auto& e : fs::directory_iterator(dir / "drive/image_02/data"))
      images.push_back(e.path());
    std::sort(images.begin(), images.end());
    for (const auto& p : images) {
      cv::Mat bgr = io::readColorImage(p),
              gt = io::readLabelPng(dir / "drive/gt/label_image_02" / p.filename());
      cv::resize(bgr, bgr, cv::Size(), 1.0 / 3, 1.0 / 3, cv::INTER_AREA);
      cv::resize(gt, gt, bgr.size(), 0, 0, cv::INTER_NEAREST);
      out.bgr.push_back(bgr), out.gt.push_back(gt);
    }
    return out;
  }();
  return f;
}

double miou(const std::vector<cv::Mat>& pred, const std::vector<cv::Mat>& gt) {
  eval::ConfusionMatrix cm;
  for (std::size_t i = 0; i < pred.size(); ++i) cm.addImages(pred[i], gt[i]);
  return eval::computeIoU(cm).miou_pct;
}

}  // namespace

TEST(EnsembleOnSimulatedFrames, BeatsEverySingleSegmenterAndReachesTheThreshold) {
  const Frames& f = frames();
  ASSERT_EQ(f.bgr.size(), 3u);
  const fs::path dir = fixtures::tempDir("sim_models");
  const std::string config = UNILIPS_CONFIG_DIR;
  const Vocabulary vocabulary = readVocabulary(config + "/fseg/vocabulary.yaml");
  const int rows = static_cast<int>(vocabulary.size());
  const auto row = [&](uint16_t id) -> int64_t { return vocabulary.rowOf(id); };
  std::vector<std::string> words(rows, "");
  for (const auto& [id, w] : kWord) words[row(id)] = w;
  const Palette oracle = palette(row);

  // Masks: one cluster per oracle palette entry, cut into 6 x 3 tiles.
  Palette clusters = oracle;
  for (std::size_t i = 0; i < clusters.value.size(); ++i)
    clusters.value[i] = static_cast<int64_t>(i);
  fixtures::saveMaskGenerator(dir / "masks.pt", clusters, 0.2f,
                              static_cast<int>(clusters.value.size()), 6, 3);
  fixtures::saveSegmenter(dir / "cityscapes.pt", partial({{lbl::kRoad, 0},
                                                          {lbl::kSidewalk, 1},
                                                          {lbl::kBuilding, 2},
                                                          {lbl::kVegetation, 8},
                                                          {lbl::kUnlabeled, 10},
                                                          {lbl::kCar, 13}}));
  fixtures::saveSegmenter(dir / "ade20k.pt",
                          partial({{lbl::kTerrain, 9},
                                   {lbl::kVegetation, 4},
                                   {lbl::kPole, 93},
                                   {lbl::kPerson, 12},
                                   {lbl::kUnlabeled, 2},
                                   {lbl::kTrafficSign, 43},
                                   {lbl::kBuilding, 0}}),
                          true, 150);
  fixtures::saveSegmenter(dir / "coco.pt", partial({{lbl::kCar, 2},
                                                    {lbl::kPerson, 0},
                                                    {lbl::kRoad, 100},
                                                    {lbl::kSidewalk, 123},
                                                    {lbl::kVegetation, 116},
                                                    {lbl::kUnlabeled, 119},
                                                    {lbl::kTrafficSign, 11}}));
  fixtures::saveCaptioner(dir / "blip.pt", oracle, words, 0.15f);
  fixtures::saveImageTextScorer(dir / "clip.pt", oracle, rows);
  fixtures::savePixelScorer(dir / "clipseg.pt", oracle, rows);
  fixtures::saveTensor(dir / "text.pt", cv::Mat::eye(rows, rows, CV_32FC1));

  EnsembleFiles files;
  files.mask_generator = dir / "masks.pt";
  files.closed_set = {{dir / "cityscapes.pt", config + "/label_tables/cityscapes.yaml"},
                      {dir / "ade20k.pt", config + "/label_tables/ade20k.yaml"},
                      {dir / "coco.pt", config + "/label_tables/coco_panoptic.yaml"}};
  files.captioner = dir / "blip.pt";
  files.image_text_scorer = dir / "clip.pt";
  files.text_embeddings = dir / "text.pt";
  files.pixel_scorer = dir / "clipseg.pt";
  files.vocabulary = config + "/fseg/vocabulary.yaml";
  const Ensemble ensemble = loadEnsemble(files, EnsembleConfig{});

  std::vector<cv::Mat> pred, oracle_pred;
  std::vector<std::vector<cv::Mat>> single(ensemble.models().closed_set.size());
  std::size_t masks = 0;
  double inside = 0;
  for (const auto& bgr : f.bgr) {
    const Segmentation s = ensemble.segmentDetailed(bgr);
    ASSERT_EQ(s.labels.size(), bgr.size());
    ASSERT_EQ(s.labels.type(), CV_16UC1);
    pred.push_back(s.labels);
    masks += s.masks.size();
    inside += cv::countNonZero(s.owner >= 0) / static_cast<double>(bgr.total());
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    // The per-pixel scorer over the whole vocabulary: the ceiling of what the fixtures know.
    const cv::Mat best =
        ensemble.models().pixel_scorer->bestPrompt(rgb, cv::Mat::eye(rows, rows, CV_32FC1));
    cv::Mat o(best.size(), CV_16UC1);
    for (int r = 0; r < o.rows; ++r)
      for (int c = 0; c < o.cols; ++c)
        o.at<uint16_t>(r, c) = vocabulary.classes()[best.at<int>(r, c)].semantickitti;
    oracle_pred.push_back(o);
    for (std::size_t i = 0; i < single.size(); ++i) {
      const auto& seg = ensemble.models().closed_set[i];
      single[i].push_back(seg.toSemanticKitti(seg.classIds(rgb)));
    }
  }
  const double m = miou(pred, f.gt);
  double best_single = 0;
  std::printf("simulated frames %dx%d: %zu masks, %.0f %% of pixels in a mask\n", f.bgr[0].cols,
              f.bgr[0].rows, masks, 100 * inside / f.bgr.size());
  for (std::size_t i = 0; i < single.size(); ++i) {
    const double s = miou(single[i], f.gt);
    best_single = std::max(best_single, s);
    std::printf("  closed-set %-14s mIoU %5.1f %%\n",
                ensemble.models().closed_set[i].table().name().c_str(), s);
  }
  std::printf("  colour oracle            mIoU %5.1f %%\n", miou(oracle_pred, f.gt));
  std::printf("  ensemble                 mIoU %5.1f %%\n", m);
  EXPECT_GT(m, kMinEnsembleMiou);
  EXPECT_GT(m, best_single);  // strictly better (measured +2.6 points; deterministic)
}
