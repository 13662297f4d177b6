#include <gtest/gtest.h>

#include "unilips/core/labels.hpp"

using namespace unilips::core;

TEST(Labels, PackAndUnpack) {
  const uint32_t w = makeLabel(label::kMovingCar, 1234);
  EXPECT_EQ(semanticOf(w), 252);
  EXPECT_EQ(instanceOf(w), 1234);
}

TEST(Labels, KnownIdsAndNames) {
  EXPECT_EQ(knownLabels().size(), 35u);
  for (uint16_t id : knownLabels()) EXPECT_NE(labelName(id), "unknown") << id;
  EXPECT_EQ(labelName(259), "moving-other-vehicle");
  EXPECT_EQ(labelName(72), "terrain");
  EXPECT_FALSE(isKnownLabel(12));
  EXPECT_FALSE(isKnownLabel(260));
}

TEST(Labels, MovableAndMovingSets) {
  for (uint16_t id : {10, 11, 13, 15, 18, 20, 30, 31, 32, 252, 259})
    EXPECT_TRUE(isMovable(id)) << id;
  for (uint16_t id : {0, 40, 44, 48, 50, 70, 72, 80, 81, 99, 251})
    EXPECT_FALSE(isMovable(id)) << id;
  EXPECT_TRUE(isMoving(251));
  EXPECT_FALSE(isMoving(10));
  EXPECT_EQ(toMoving(label::kCar), label::kMovingCar);
  EXPECT_EQ(toMoving(label::kPerson), label::kMovingPerson);
  EXPECT_EQ(toMoving(label::kBicyclist), label::kMovingBicyclist);
  EXPECT_EQ(toMoving(label::kRoad), label::kRoad);
  for (uint16_t id : knownLabels()) {
    if (isMoving(id) && id != label::kMoving) {
      EXPECT_EQ(toMoving(toStatic(id)), id);
    }
  }
}

namespace unilips::core {
namespace {

TEST(ParseLabel, NamesIdsAndRejects) {
  EXPECT_EQ(parseLabel("car"), std::optional<uint16_t>(10));
  EXPECT_EQ(parseLabel("moving-car"), std::optional<uint16_t>(252));
  EXPECT_EQ(parseLabel("unlabelled"), std::optional<uint16_t>(0));
  EXPECT_EQ(parseLabel("unlabeled"), std::optional<uint16_t>(0));
  EXPECT_EQ(parseLabel("40"), std::optional<uint16_t>(40));
  EXPECT_EQ(parseLabel("0"), std::optional<uint16_t>(0));
  EXPECT_FALSE(parseLabel("41"));  // not a SemanticKITTI id
  EXPECT_FALSE(parseLabel("70000"));
  EXPECT_FALSE(parseLabel("-10"));
  EXPECT_FALSE(parseLabel("cars"));
  EXPECT_FALSE(parseLabel(""));
}

}  // namespace
}  // namespace unilips::core
