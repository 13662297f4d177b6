#include <gtest/gtest.h>

#include <map>
#include <random>

#include "unilips/core/kdtree.hpp"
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

namespace unilips::outputs {
namespace {

// The rules of moving_objects.hpp computed the plain way, from a k-NN search over all the
// points concerned: the reference for the grid counts and the vote.
std::vector<uint8_t> referenceMoving(const std::vector<Eigen::Vector3f>& pts,
                                     const std::vector<uint8_t>& candidate, float r) {
  std::vector<std::size_t> index;
  std::vector<Eigen::Vector3f> sub;
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (candidate[k]) index.push_back(k), sub.push_back(pts[k]);
  const core::KdTree tree(sub);
  std::vector<uint8_t> moving(pts.size(), 0);
  for (std::size_t j = 0; j < sub.size(); ++j) {
    const auto nn = tree.knn(sub[j], 3);  // itself and 2 others
    moving[index[j]] = nn.size() == 3 && nn.back().distance_sq <= r * r;
  }
  return moving;
}

std::vector<uint16_t> referenceLabels(const std::vector<Eigen::Vector3f>& pts,
                                      const std::vector<uint8_t>& moving,
                                      std::vector<uint16_t> labels, float r) {
  std::vector<std::size_t> index;
  std::vector<Eigen::Vector3f> sub;
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (moving[k]) index.push_back(k), sub.push_back(pts[k]);
  const core::KdTree tree(sub);
  std::vector<uint16_t> out(sub.size());
  for (std::size_t j = 0; j < sub.size(); ++j) {
    const uint16_t own = core::toStatic(labels[index[j]]);
    const auto twin = [](uint16_t l) {
      return l == lbl::kBicycle      ? lbl::kMovingBicyclist
             : l == lbl::kMotorcycle ? lbl::kMovingMotorcyclist
                                     : core::toMoving(l);
    };
    if (core::isMovable(own)) {
      out[j] = twin(own);
      continue;
    }
    std::map<uint16_t, int> votes;
    for (const auto& nb : tree.knn(sub[j], 16)) {
      if (nb.distance_sq > r * r) break;
      const uint16_t l = core::toStatic(labels[index[nb.index]]);
      if (core::isMovable(l)) ++votes[l];
    }
    uint16_t best = lbl::kCar;
    int most = 0;
    for (const auto& [l, v] : votes)
      if (v > most) best = l, most = v;
    out[j] = twin(best);
  }
  for (std::size_t j = 0; j < sub.size(); ++j) labels[index[j]] = out[j];
  return labels;
}

// Random clusters of candidates (dense, sparse, lone points, pairs at about the radius) with
// a mix of labels: the moving flags and labels equal the reference's, point for point.
TEST(MovingObjects, GridCountsAndVotesEqualTheKnnReference) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f), wide(-40.f, 40.f);
  const std::vector<uint16_t> palette = {lbl::kCar,   lbl::kRoad,    lbl::kPerson,   lbl::kBuilding,
                                         lbl::kTruck, lbl::kBicycle, lbl::kUnlabeled};
  std::vector<Eigen::Vector3f> pts;
  std::vector<uint16_t> labels;
  for (int c = 0; c < 60; ++c) {
    const Eigen::Vector3f centre(wide(rng), wide(rng), 0.1f * wide(rng));
    const float spread = c % 3 == 0 ? 0.3f : c % 3 == 1 ? 1.2f : 3.f;
    const int n = c % 5 == 0 ? 2 : 10 + c * 7;
    for (int k = 0; k < n; ++k) {
      pts.push_back(centre + spread * Eigen::Vector3f(u(rng), u(rng), u(rng)));
      labels.push_back(palette[(c + (k % 4 == 0 ? k : 0)) % palette.size()]);
    }
  }
  for (int k = 0; k < 300; ++k) {  // lone points, and pairs about 1 m apart
    pts.emplace_back(wide(rng), wide(rng), 5.f);
    labels.push_back(palette[k % palette.size()]);
    if (k % 3 == 0)
      pts.push_back(pts.back() + Eigen::Vector3f(1.f, 0.f, 0.f)), labels.push_back(lbl::kCar);
  }
  std::vector<uint8_t> candidate(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) candidate[k] = k % 7 != 0;
  for (const float r : {0.3f, 1.f}) {
    MovingObjectsConfig config;
    config.neighbour_radius_m = r;
    const auto moving = movingFromCandidates(pts, candidate, config);
    ASSERT_EQ(moving, referenceMoving(pts, candidate, r)) << "r " << r;
    ASSERT_GT(std::count(moving.begin(), moving.end(), 1), 1000);
    ASSERT_LT(std::count(moving.begin(), moving.end(), 1), static_cast<long>(pts.size()) - 300);
    std::vector<uint16_t> got = labels;
    labelMovingPoints(pts, moving, got, config);
    EXPECT_EQ(got, referenceLabels(pts, moving, labels, r)) << "r " << r;
  }
}

}  // namespace
}  // namespace unilips::outputs
