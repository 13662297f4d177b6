// The 11-class / 6-category reductions, and the SemanticKITTI metric on the real labelled
// frames with hand-made predictions whose scores are known by counting.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>

#include "unilips/core/labels.hpp"
#include "unilips/eval/semantic_reductions.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/sequence.hpp"

namespace unilips::eval {
namespace {

namespace fs = std::filesystem;

TEST(SemanticReductions, CodeTablesMatchTheConfigFile) {
  const YAML::Node root =
      YAML::LoadFile((fs::path(UNILIPS_CONFIG_DIR) / "semantic_reductions.yaml").string());
  for (const Reduction* r : {&classes11(), &categories6()}) {
    const YAML::Node node = root[r->name];
    ASSERT_TRUE(node && node.IsMap()) << r->name;
    ASSERT_EQ(node.size(), r->groups.size()) << r->name;
    std::array<int, kNumTrainClasses> from_file{};
    int g = 0;
    for (const auto& kv : node) {
      ++g;
      EXPECT_EQ(kv.first.as<std::string>(), r->groups[g - 1]);
      for (const auto& member : kv.second) {
        int id = 0;
        for (int c = 1; c < kNumTrainClasses; ++c)
          if (trainClassName(c) == member.as<std::string>()) id = c;
        ASSERT_NE(id, 0) << member.as<std::string>();
        from_file[id] = g;
      }
    }
    EXPECT_EQ(from_file, r->group) << r->name;
    for (int c = 1; c < kNumTrainClasses; ++c) EXPECT_NE(r->group[c], 0) << trainClassName(c);
  }
}

TEST(SemanticReductions, HandComputedGroupIoU) {
  ConfusionMatrix cm;
  // truck predicted as car 10 times, 30 cars right, 20 trucks right, 5 road predicted truck.
  for (int i = 0; i < 30; ++i) cm.add(core::label::kCar, core::label::kCar);
  for (int i = 0; i < 10; ++i) cm.add(core::label::kCar, core::label::kTruck);
  for (int i = 0; i < 20; ++i) cm.add(core::label::kTruck, core::label::kTruck);
  for (int i = 0; i < 5; ++i) cm.add(core::label::kTruck, core::label::kRoad);
  for (int i = 0; i < 50; ++i) cm.add(core::label::kRoad, core::label::kRoad);
  // 19 classes: car 30/40, truck 20/35, road 50/55.
  EXPECT_NEAR(computeIoU(cm).miou_pct, 100.0 * (30.0 / 40 + 20.0 / 35 + 50.0 / 55) / 3, 1e-9);
  // 6 categories: vehicle = car + truck: TP 60, FP 5 (road predicted truck), FN 0; flat 50/55.
  const IoUResult cat = computeReducedIoU(cm, categories6());
  EXPECT_EQ(cat.num_defined, 2);
  EXPECT_NEAR(cat.miou_pct, 100.0 * (60.0 / 65 + 50.0 / 55) / 2, 1e-9);
  // 11 classes: car 30/40 (10 trucks predicted car are FP), other-vehicle 20/35, road 50/55.
  EXPECT_NEAR(computeReducedIoU(cm, classes11()).miou_pct,
              100.0 * (30.0 / 40 + 20.0 / 35 + 50.0 / 55) / 3, 1e-9);
}

TEST(SemanticKittiFrames, GroundTruthScoresHundredAndOneReplacedClassScoresByCounting) {
  const auto seq = io::openSequence(fs::path(UNILIPS_DATA_DIR) / "semantickitti/sequences/00");
  ASSERT_EQ(seq->numFrames(), 3u);
  ConfusionMatrix exact, replaced;
  std::map<int, int64_t> count;  // training id -> points (truth labelled)
  for (std::size_t i = 0; i < seq->numFrames(); ++i) {
    const auto gt = *seq->labels(i);
    exact.addLabels(gt, gt);
    std::vector<uint32_t> pred = gt;
    for (auto& w : pred)
      if (learningMap(core::semanticOf(w)) == 1) w = core::label::kRoad;  // every car -> road
    replaced.addLabels(pred, gt);
    for (uint32_t w : gt) ++count[learningMap(core::semanticOf(w))];
  }
  count.erase(0);
  ASSERT_GT(count[1], 1000);  // the frames have cars ...
  ASSERT_GT(count[9], 1000);  // ... and road
  const IoUResult e = computeIoU(exact);
  EXPECT_DOUBLE_EQ(e.miou_pct, 100.0);
  EXPECT_EQ(e.num_defined, static_cast<int>(count.size()));
  EXPECT_DOUBLE_EQ(computeReducedIoU(exact, classes11()).miou_pct, 100.0);
  EXPECT_DOUBLE_EQ(computeReducedIoU(exact, categories6()).miou_pct, 100.0);

  // By counting: car IoU 0; road IoU = road / (road + car); every other present class 100.
  const IoUResult r = computeIoU(replaced);
  const double road = 100.0 * count[9] / static_cast<double>(count[9] + count[1]);
  EXPECT_DOUBLE_EQ(r.iou_pct[1], 0.0);
  EXPECT_NEAR(r.iou_pct[9], road, 1e-9);
  const double n = static_cast<double>(count.size());
  EXPECT_NEAR(r.miou_pct, (100.0 * (n - 2) + road) / n, 1e-9);
}

}  // namespace
}  // namespace unilips::eval
