#include <gtest/gtest.h>

#include <limits>
#include <random>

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

namespace unilips::outputs {
namespace {

// readOffMaps gives what scanSemantics over M and over M_refined, and movingObjects' candidate
// test over M_refined give separately.
TEST(ScanSemantics, ReadOffMapsEqualsTheSeparateQueries) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-4.f, 4.f);
  std::vector<Eigen::Vector3f> map(6000), scan(3000);
  for (auto& p : map) p = {u(rng), u(rng), 0.3f * u(rng)};
  for (auto& p : scan) p = {u(rng), u(rng), 0.3f * u(rng)};
  scan[5] = map[7];  // exact hits and a non-finite point
  scan[6].x() = std::numeric_limits<float>::quiet_NaN();
  std::vector<uint16_t> map_labels(map.size()), lifted(scan.size());
  for (auto& l : map_labels) l = static_cast<uint16_t>(rng() % 3 == 0 ? 0 : 40 + rng() % 20);
  for (auto& l : lifted) l = static_cast<uint16_t>(rng() % 2 == 0 ? 0 : 10);
  std::vector<uint8_t> refined(map.size());
  std::vector<Eigen::Vector3f> refined_points;
  std::vector<uint16_t> refined_labels;
  for (std::size_t m = 0; m < map.size(); ++m)
    if ((refined[m] = rng() % 5 != 0)) {
      refined_points.push_back(map[m]);
      refined_labels.push_back(map_labels[m]);
    }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  const fusion::MapIndex index(map), refined_index(refined_points);
  const fusion::ScanMatches matches = fusion::matchScan(index, scan, T.cast<float>(), 0.3f);
  for (const double gap : {0.1, 0.15, 0.3}) {
    const ScanSemanticsConfig config;
    const MapReadout got =
        readOffMaps(scan, T, index, matches, refined, &map_labels, lifted, config, gap);
    EXPECT_EQ(got.propagated, scanSemantics(scan, T, index, map_labels, lifted, config).labels);
    EXPECT_EQ(got.refined,
              scanSemantics(scan, T, refined_index, refined_labels, lifted, config).labels);
    const Eigen::Isometry3f Tf = T.cast<float>();
    for (std::size_t k = 0; k < scan.size(); ++k)
      ASSERT_EQ(got.candidate[k], refined_index.nearest(Tf * scan[k], static_cast<float>(gap)) < 0)
          << k;
    const MapReadout bare = readOffMaps(scan, T, index, matches, refined, nullptr, {}, config, gap);
    EXPECT_EQ(bare.candidate, got.candidate);
    EXPECT_TRUE(bare.propagated.empty() && bare.refined.empty());
  }
  EXPECT_THROW(readOffMaps(scan, T, index, matches, refined, &map_labels, {1, 2}, {}, 0.15),
               std::invalid_argument);
  EXPECT_THROW(readOffMaps(scan, T, index, matches, refined, &map_labels, lifted, {}, -1.0),
               std::invalid_argument);
  EXPECT_THROW(readOffMaps(scan, T, index, matches, refined, &map_labels, lifted, {}, 0.5),
               std::invalid_argument);  // matches searched 0.3 m only
}

}  // namespace
}  // namespace unilips::outputs
