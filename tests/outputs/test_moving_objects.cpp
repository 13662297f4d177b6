#include <gtest/gtest.h>

#include "unilips/core/labels.hpp"
#include "unilips/outputs/moving_objects.hpp"

namespace unilips::outputs {
namespace {

namespace lbl = core::label;

// A wall at x = 10 (the map), scanned from a pose 1 m along x: scan points on the wall have a
// map point, the rest do not.
struct Scene {
  std::vector<Eigen::Vector3f> map, scan;
  Eigen::Isometry3d T_world_scan = Eigen::Isometry3d::Identity();
};

Scene scene() {
  Scene s;
  s.T_world_scan.translation() = Eigen::Vector3d(1, 0, 0);
  for (float y = -5; y <= 5; y += 0.1f)
    for (float z = 0; z <= 3; z += 0.1f) s.map.emplace_back(10.f, y, z);
  for (float y = -4; y <= 4; y += 0.2f)
    for (float z = 0.1f; z <= 2.9f; z += 0.2f) s.scan.emplace_back(9.f, y, z);  // on the wall
  return s;
}

TEST(MovingObjects, UnexplainedClustersMoveIsolatedPointsDoNot) {
  Scene s = scene();
  const std::size_t wall = s.scan.size();
  for (int i = 0; i < 10; ++i) s.scan.emplace_back(4.f + 0.1f * i, 2.f, 1.f);  // a cluster
  s.scan.emplace_back(4.f, -3.f, 1.f);                                         // alone
  s.scan.emplace_back(6.f, -3.f, 1.f), s.scan.emplace_back(6.5f, -3.f, 1.f);   // a pair
  const fusion::MapIndex map(s.map);
  const auto moving = movingObjects(s.scan, s.T_world_scan, map);
  for (std::size_t k = 0; k < wall; ++k) ASSERT_EQ(moving[k], 0) << k;
  for (std::size_t k = wall; k < wall + 10; ++k) EXPECT_EQ(moving[k], 1) << k;
  EXPECT_EQ(moving[wall + 10], 0);  // no other candidate within 1 m
  EXPECT_EQ(moving[wall + 11], 0);  // one other candidate: the paper asks for 2
  EXPECT_EQ(moving[wall + 12], 0);
  // A triple within 1 m: each point has 2 others.
  s.scan.emplace_back(6.9f, -3.f, 1.f);
  const auto triple = movingObjects(s.scan, s.T_world_scan, map);
  EXPECT_EQ(triple[wall + 11] + triple[wall + 12] + triple[wall + 13], 3);
}

TEST(MovingObjects, CorrespondenceRadiusIsFifteenCentimetres) {
  Scene s = scene();
  const std::size_t n = s.scan.size();
  for (int i = 0; i < 4; ++i) s.scan.emplace_back(8.9f, 0.05f * i, 1.f);  // 0.1 m off the wall
  for (int i = 0; i < 4; ++i) s.scan.emplace_back(8.8f, 2.f + 0.05f * i, 1.f);  // 0.2 m off
  const auto moving = movingObjects(s.scan, s.T_world_scan, fusion::MapIndex(s.map));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(moving[n + i], 0);
  for (int i = 4; i < 8; ++i) EXPECT_EQ(moving[n + i], 1);
  MovingObjectsConfig paper_radius;  // the IWU's 0.30 m explains both groups
  paper_radius.no_correspondence_m = 0.30;
  const auto wide = movingObjects(s.scan, s.T_world_scan, fusion::MapIndex(s.map), paper_radius);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(wide[n + i], 0);
}

TEST(MovingObjects, LabelsTakeMovingTwins) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 4; ++i) pts.emplace_back(0.1f * i, 0, 0);       // object A
  for (int i = 0; i < 3; ++i) pts.emplace_back(10 + 0.1f * i, 0, 0);  // object B
  for (int i = 0; i < 2; ++i) pts.emplace_back(20 + 0.1f * i, 0, 0);  // object C
  pts.emplace_back(30, 0, 0);                                         // static point
  std::vector<uint8_t> moving(pts.size(), 1);
  moving.back() = 0;
  std::vector<uint16_t> labels = {lbl::kCar,     lbl::kCar,     lbl::kRoad, lbl::kPerson,
                                  lbl::kBicycle, lbl::kRoad,    lbl::kRoad, lbl::kBuilding,
                                  lbl::kTerrain, lbl::kBuilding};
  labelMovingPoints(pts, moving, labels);
  EXPECT_EQ(labels[0], lbl::kMovingCar);
  EXPECT_EQ(labels[1], lbl::kMovingCar);
  EXPECT_EQ(labels[2], lbl::kMovingCar);  // road inside a car-majority object: moving-car
  EXPECT_EQ(labels[3], lbl::kMovingPerson);
  EXPECT_EQ(labels[4], lbl::kMovingBicyclist);  // bicycle has no moving twin
  EXPECT_EQ(labels[5], lbl::kMovingBicyclist);
  EXPECT_EQ(labels[7], lbl::kMovingCar);  // no movable label nearby: moving-car
  EXPECT_EQ(labels[8], lbl::kMovingCar);
  EXPECT_EQ(labels[9], lbl::kBuilding);  // not moving: untouched
  std::vector<uint16_t> wrong(3);
  EXPECT_THROW(labelMovingPoints(pts, moving, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace unilips::outputs

namespace unilips::outputs {
namespace {

// The candidate flags alone: three candidates within 1 m move, a fourth far away does not.
TEST(MovingObjects, FromCandidates) {
  const std::vector<Eigen::Vector3f> scan = {
      {0, 0, 0}, {0.5f, 0, 0}, {0, 0.5f, 0}, {9, 9, 0}, {0.2f, 0.2f, 0}};
  const std::vector<uint8_t> candidate = {1, 1, 1, 1, 0};
  EXPECT_EQ(movingFromCandidates(scan, candidate), (std::vector<uint8_t>{1, 1, 1, 0, 0}));
  EXPECT_THROW(movingFromCandidates(scan, {1, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace unilips::outputs
