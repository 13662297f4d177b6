// Captioner words become vocabulary classes: phrases before words, plurals, each class once in
// order of mention; malformed vocabularies are refused.
#include <gtest/gtest.h>

#include <string>

#include "unilips/core/labels.hpp"
#include "unilips/fseg/loader.hpp"
#include "unilips/fseg/vocabulary.hpp"
#include "unilips/io/error.hpp"

using namespace unilips;
using fseg::Vocabulary;
namespace lbl = core::label;

namespace {
Vocabulary small() {
  return Vocabulary({{lbl::kCar, "a car"},
                     {lbl::kPole, "a pole"},
                     {lbl::kTrafficSign, "a sign"},
                     {lbl::kVegetation, "trees"},
                     {lbl::kTrunk, "a trunk"}},
                    {{"car", lbl::kCar},
                     {"sedan", lbl::kCar},
                     {"pole", lbl::kPole},
                     {"light pole", lbl::kPole},
                     {"traffic light", lbl::kTrafficSign},
                     {"tree", lbl::kVegetation},
                     {"tree trunk", lbl::kTrunk}});
}
}  // namespace

TEST(Vocabulary, CaptionToClassesInOrderOfMentionEachOnce) {
  const auto v = small();
  EXPECT_EQ(v.classesIn("A red Sedan next to a tree, and another car."),
            (std::vector<uint16_t>{lbl::kCar, lbl::kVegetation}));
  // The longest phrase wins: "tree trunk" is a trunk, not a tree; "traffic light" a sign, then
  // "light pole" a pole.
  EXPECT_EQ(v.classesIn("tree trunk by a traffic light pole"),
            (std::vector<uint16_t>{lbl::kTrunk, lbl::kTrafficSign, lbl::kPole}));
  EXPECT_EQ(v.classesIn("two sedans; poles"), (std::vector<uint16_t>{lbl::kCar, lbl::kPole}));
  EXPECT_TRUE(v.classesIn("a dog on the beach").empty());
  EXPECT_EQ(v.rowOf(lbl::kPole), 1);
  EXPECT_EQ(v.rowOf(lbl::kRoad), -1);
}

TEST(Vocabulary, RefusesInconsistentTables) {
  EXPECT_THROW(Vocabulary({{lbl::kCar, "a"}, {lbl::kCar, "b"}}, {}), std::invalid_argument);
  EXPECT_THROW(Vocabulary({{lbl::kCar, ""}}, {}), std::invalid_argument);
  EXPECT_THROW(Vocabulary({{7, "x"}}, {}), std::invalid_argument);  // not a SemanticKITTI id
  EXPECT_THROW(Vocabulary({{lbl::kCar, "a"}}, {{"road", lbl::kRoad}}), std::invalid_argument);
  EXPECT_THROW(Vocabulary({{lbl::kCar, "a"}}, {{"Car", lbl::kCar}}), std::invalid_argument);
  EXPECT_THROW(Vocabulary({{lbl::kCar, "a"}}, {{"car", lbl::kCar}, {"car", lbl::kCar}}),
               std::invalid_argument);
}

TEST(Vocabulary, ShippedVocabularyReads) {
  const auto v = fseg::readVocabulary(std::string(UNILIPS_CONFIG_DIR) + "/fseg/vocabulary.yaml");
  EXPECT_GE(v.size(), 20u);
  EXPECT_EQ(v.classes().front().semantickitti, lbl::kUnlabeled);
  EXPECT_EQ(v.classesIn("a white suv parked near trees"),
            (std::vector<uint16_t>{lbl::kCar, lbl::kVegetation}));
  EXPECT_EQ(v.classesIn("a man riding a bike on the sidewalk"),
            (std::vector<uint16_t>{lbl::kPerson, lbl::kBicycle, lbl::kSidewalk}));
  EXPECT_THROW(fseg::readVocabulary("/nonexistent/vocabulary.yaml"), io::InputError);
}
