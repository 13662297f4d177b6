// The closed-set label tables of config/label_tables read back with the sizes and a few known
// mappings of their label spaces, and every class they map to is in the ensemble's vocabulary.
#include <gtest/gtest.h>

#include <string>

#include "unilips/core/labels.hpp"
#include "unilips/fseg/loader.hpp"
#include "unilips/io/label_table_file.hpp"

using namespace unilips;
namespace lbl = core::label;

namespace {
core::LabelTable table(const std::string& name) {
  return io::readLabelTable(std::string(UNILIPS_CONFIG_DIR) + "/label_tables/" + name + ".yaml");
}
uint16_t byName(const core::LabelTable& t, const std::string& name) {
  const auto* e = t.find(name);
  EXPECT_NE(e, nullptr) << name;
  return e ? e->semantickitti : 0xFFFF;
}
}  // namespace

TEST(LabelTables, CityscapesTrainIds) {
  const auto t = table("cityscapes");
  EXPECT_EQ(t.entries().size(), 19u);
  EXPECT_EQ(t.map(0), lbl::kRoad);  // trainId 0 road
  EXPECT_EQ(t.map(1), lbl::kSidewalk);
  EXPECT_EQ(t.map(8), lbl::kVegetation);
  EXPECT_EQ(t.map(10), lbl::kUnlabeled);  // sky
  EXPECT_EQ(t.map(13), lbl::kCar);
  EXPECT_EQ(t.map(18), lbl::kBicycle);
  EXPECT_EQ(t.map(255), lbl::kUnlabeled);  // ignore id -> fallback
  EXPECT_EQ(byName(t, "car"), lbl::kCar);
}

TEST(LabelTables, Ade20kSceneParse150) {
  const auto t = table("ade20k");
  EXPECT_EQ(t.entries().size(), 150u);
  EXPECT_EQ(t.map(0), lbl::kBuilding);    // wall (our choice)
  EXPECT_EQ(t.map(4), lbl::kVegetation);  // tree
  EXPECT_EQ(t.map(6), lbl::kRoad);
  EXPECT_EQ(t.map(12), lbl::kPerson);
  EXPECT_EQ(t.map(20), lbl::kCar);
  EXPECT_EQ(t.map(127), lbl::kBicycle);
  EXPECT_EQ(t.map(2), lbl::kUnlabeled);  // sky
  EXPECT_EQ(byName(t, "tree"), lbl::kVegetation);
  EXPECT_EQ(byName(t, "flag"), lbl::kOtherObject);
  EXPECT_EQ(t.find("flag")->source_id, 149u);
}

TEST(LabelTables, CocoPanoptic133) {
  const auto t = table("coco_panoptic");
  EXPECT_EQ(t.entries().size(), 133u);
  EXPECT_EQ(t.map(0), lbl::kPerson);
  EXPECT_EQ(t.map(2), lbl::kCar);
  EXPECT_EQ(t.map(7), lbl::kTruck);
  EXPECT_EQ(t.map(100), lbl::kRoad);  // road is stuff id 100
  EXPECT_EQ(byName(t, "car"), lbl::kCar);
  EXPECT_EQ(byName(t, "tree-merged"), lbl::kVegetation);
  EXPECT_EQ(t.find("tree-merged")->source_id, 116u);
  EXPECT_EQ(t.find("rug-merged")->source_id, 132u);
}

TEST(LabelTables, EveryTargetIsInTheVocabulary) {
  const auto vocabulary =
      fseg::readVocabulary(std::string(UNILIPS_CONFIG_DIR) + "/fseg/vocabulary.yaml");
  for (const char* name : {"cityscapes", "ade20k", "coco_panoptic"}) {
    const auto t = table(name);
    EXPECT_GE(vocabulary.rowOf(t.fallback()), 0) << name;
    for (const auto& e : t.entries())
      EXPECT_GE(vocabulary.rowOf(e.semantickitti), 0) << name << ": " << e.name;
  }
}
