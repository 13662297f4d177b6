#include <gtest/gtest.h>

#include "unilips/core/labels.hpp"
#include "unilips/outputs/scan_semantics.hpp"

namespace unilips::outputs {
namespace {

namespace lbl = core::label;

TEST(ScanSemantics, MapLabelWhereThereIsACorrespondenceLiftedGuessElsewhere) {
  const std::vector<Eigen::Vector3f> map = {{10, 0, 0}, {10, 1, 0}, {10, 2, 0}};
  const std::vector<uint16_t> map_labels = {lbl::kBuilding, lbl::kVegetation, 0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(2, 0, 0);  // scan frame = world shifted by 2 m in x
  const std::vector<Eigen::Vector3f> scan = {
      {8.05f, 0, 0},      // 5 cm from the building point
      {8.f, 1.15f, 0},    // 15 cm from the vegetation point
      {8.f, 1.5f, 0.3f},  // no map point within 0.2 m
      {8.f, 2.f, 0},      // on an unlabelled map point
  };
  const std::vector<uint16_t> lifted = {lbl::kCar, 0, lbl::kPole, lbl::kRoad};
  const ScanSemantics s = scanSemantics(scan, T, fusion::MapIndex(map), map_labels, lifted);
  EXPECT_EQ(s.labels,
            (std::vector<uint16_t>{lbl::kBuilding, lbl::kVegetation, lbl::kPole, lbl::kRoad}));
  EXPECT_EQ(s.from_map, 2u);
  ScanSemanticsConfig tight;
  tight.correspondence_m = 0.1;
  EXPECT_EQ(scanSemantics(scan, T, fusion::MapIndex(map), map_labels, lifted, tight).labels[1], 0);
  EXPECT_THROW(scanSemantics(scan, T, fusion::MapIndex(map), map_labels, {1, 2}),
               std::invalid_argument);
}

}  // namespace
}  // namespace unilips::outputs
