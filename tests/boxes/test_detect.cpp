#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "unilips/core/labels.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/outputs/boxes/detect.hpp"

namespace unilips::boxes {
namespace {

namespace lbl = core::label;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.1;  // s between scans (10 Hz)

// An upright box moving at constant velocity in the world (heading along its velocity).
struct Mover {
  Eigen::Vector3d centre0;  // m, world, at t = 0
  Eigen::Vector2d velocity;
  Eigen::Vector3d lwh;
  uint16_t label;  // moving-* id of its points
  double yaw() const { return std::atan2(velocity.y(), velocity.x()); }
  Eigen::Vector3d centreAt(double t) const {
    return centre0 + t * Eigen::Vector3d(velocity.x(), velocity.y(), 0);
  }
};

// The ego's refined pose at scan k: driving and turning, slightly rolled and pitched.
Eigen::Isometry3d egoPose(int k) {
  return core::fromRollPitchYaw(0.004, -0.006, 0.3 + 0.04 * k,
                                Eigen::Vector3d(5 + 1.0 * k, 2 + 0.4 * k, 1.7));
}

// Random points on the side faces and top of the mover at time t that face the sensor.
std::vector<Eigen::Vector3d> visibleSurface(const Mover& m, double t, const Eigen::Vector3d& sensor,
                                            int per_face, std::mt19937& rng) {
  std::uniform_real_distribution<double> r(-0.5, 0.5);
  const Eigen::Vector3d c = m.centreAt(t), h = 0.5 * m.lwh;
  const double cy = std::cos(m.yaw()), sy = std::sin(m.yaw());
  const Eigen::Vector3d u(cy, sy, 0), v(-sy, cy, 0), z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d normals[5] = {u, -u, v, -v, z};
  const double offsets[5] = {h.x(), h.x(), h.y(), h.y(), h.z()};
  std::vector<Eigen::Vector3d> out;
  for (int f = 0; f < 5; ++f) {
    if (normals[f].dot(sensor - (c + offsets[f] * normals[f])) <= 0) continue;
    for (int i = 0; i < per_face; ++i) {
      Eigen::Vector3d local(2 * h.x() * r(rng), 2 * h.y() * r(rng), 2 * h.z() * r(rng));
      local[f / 2] = f == 4 ? h.z() : (f % 2 == 0 ? offsets[f] : -offsets[f]);
      out.push_back(c + local.x() * u + local.y() * v + local.z() * z);
    }
  }
  return out;
}

struct Scene {
  std::vector<MovingScan> scans;
  std::vector<std::vector<int>> points_of;  // per scan, per mover: how many points
};

// Scans 0..n-1 of the movers (mover j visible in scans [first[j], last[j]]) plus isolated noise
// points (moving-car, at least 4 m from everything and from each other).
Scene makeScene(const std::vector<Mover>& movers, int num_scans, const std::vector<int>& first,
                const std::vector<int>& last, int noise_per_scan, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Scene s;
  for (int k = 0; k < num_scans; ++k) {
    MovingScan scan;
    scan.T_world_lidar = egoPose(k);
    const Eigen::Isometry3d T_lidar_world = scan.T_world_lidar.inverse();
    const Eigen::Vector3d sensor = scan.T_world_lidar.translation();
    std::vector<int> counts;
    for (std::size_t j = 0; j < movers.size(); ++j) {
      if (k < first[j] || k > last[j]) {
        counts.push_back(0);
        continue;
      }
      const int per_face = movers[j].label == lbl::kMovingCar ? 150 : 40;
      const auto pts = visibleSurface(movers[j], k * kDt, sensor, per_face, rng);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        scan.points_sensor.push_back((T_lidar_world * pts[i]).cast<float>());
        // Every 10th car point carries a wrong movable class, every 7th a static one.
        uint16_t l = movers[j].label;
        if (l == lbl::kMovingCar && i % 10 == 0) l = lbl::kMovingPerson;
        if (i % 7 == 0) l = lbl::kRoad;
        scan.labels.push_back(l);
      }
      counts.push_back(static_cast<int>(pts.size()));
    }
    std::vector<Eigen::Vector3d> noise;
    while (static_cast<int>(noise.size()) < noise_per_scan) {
      const Eigen::Vector3d q = sensor + Eigen::Vector3d(40 * u(rng), 40 * u(rng), 1.5 * u(rng));
      bool far = true;
      for (const auto& m : movers) far = far && (q - m.centreAt(k * kDt)).head<2>().norm() > 8;
      for (const auto& o : noise) far = far && (q - o).norm() > 4;
      if (far) noise.push_back(q);
    }
    for (const auto& q : noise) {
      scan.points_sensor.push_back((T_lidar_world * q).cast<float>());
      scan.labels.push_back(lbl::kMovingCar);
    }
    s.scans.push_back(std::move(scan));
    s.points_of.push_back(counts);
  }
  return s;
}

const Mover kCar{{22, 9, 0.75}, {12, 2}, {4.4, 1.8, 1.5}, lbl::kMovingCar};
const Mover kPedestrian{{16, -3, 0.85}, {0.3, 1.4}, {0.6, 0.6, 1.7}, lbl::kMovingPerson};

const core::Box3* findLabel(const std::vector<core::Box3>& boxes, uint16_t label) {
  for (const auto& b : boxes)
    if (b.label == label) return &b;
  return nullptr;
}

// The mover's true centre at scan k's time, in scan k's LiDAR frame.
Eigen::Vector3d truthIn(const Mover& m, int k) {
  return egoPose(k).inverse() * m.centreAt(k * kDt);
}

double yawError(double a, double b) {
  return std::abs(std::remainder(a - b, kPi));
}

TEST(DetectBoxes, TwoMoversInAThreeScanWindow) {
  const Scene s = makeScene({kCar, kPedestrian}, 3, {0, 0}, {2, 2}, 12, 1);
  const auto boxes = detectBoxes(s.scans, 1);
  ASSERT_EQ(boxes.size(), 2u);  // the noise points make no box
  const core::Box3* car = findLabel(boxes, lbl::kCar);
  const core::Box3* ped = findLabel(boxes, lbl::kPerson);
  ASSERT_TRUE(car && ped);
  // Fitted to the centre scan's points (the L of rear and side plus the top): centre 10 cm,
  // size 10 cm, yaw 2 deg (roll and pitch of the ego tilt the boxes by < 0.5 deg).
  EXPECT_LT((car->centre - truthIn(kCar, 1)).norm(), 0.1);
  EXPECT_LT((car->size_lwh - kCar.lwh).cwiseAbs().maxCoeff(), 0.1);
  const double ego_yaw = 0.3 + 0.04;
  EXPECT_LT(yawError(car->yaw, kCar.yaw() - ego_yaw), 2 * kPi / 180);
  EXPECT_LT((ped->centre - truthIn(kPedestrian, 1)).norm(), 0.1);
  EXPECT_LT((ped->size_lwh - kPedestrian.lwh).cwiseAbs().maxCoeff(), 0.1);
  // Every point of a mover is in its cluster: counts, score and attributes exactly.
  EXPECT_EQ(car->num_points, s.points_of[1][0]);
  const double n_car = s.points_of[0][0] + s.points_of[1][0] + s.points_of[2][0];
  EXPECT_NEAR(car->score, n_car / (n_car + 50), 1e-12);
  EXPECT_EQ(ped->num_points, s.points_of[1][1]);
  for (const auto* b : {car, ped}) {
    EXPECT_TRUE(b->moving);
    EXPECT_EQ(b->track_id, -1);
    EXPECT_EQ(b->velocity_xy, Eigen::Vector2d::Zero());
    EXPECT_GT(b->score, 0.5);
    EXPECT_LT(b->score, 1.0);
  }
}

TEST(DetectBoxes, FittingOnTheWholeWindowSmearsAFastCar) {
  const Scene s = makeScene({kCar}, 3, {0}, {2}, 0, 2);
  DetectConfig cfg;
  cfg.fit_on_current_scan = false;
  const auto smeared = detectBoxes(s.scans, 1, cfg);
  ASSERT_EQ(smeared.size(), 1u);
  // 12.2 m/s over +-0.1 s: about 2.4 m longer than the car.
  EXPECT_GT(smeared[0].size_lwh.x(), kCar.lwh.x() + 1.8);
  const auto sharp = detectBoxes(s.scans, 1);
  ASSERT_EQ(sharp.size(), 1u);
  EXPECT_LT(std::abs(sharp[0].size_lwh.x() - kCar.lwh.x()), 0.1);
}

TEST(DetectBoxes, FewCentreScanPointsFallBackToTheWindow) {
  // The pedestrian appears in scan 2 only: at centre 1 it has no centre-scan points, so its box
  // is fitted to scan 2's points (in scan 1's frame) and counts no points of scan 1.
  const Scene s = makeScene({kCar, kPedestrian}, 3, {0, 2}, {2, 2}, 0, 3);
  const auto boxes = detectBoxes(s.scans, 1);
  ASSERT_EQ(boxes.size(), 2u);
  const core::Box3* ped = findLabel(boxes, lbl::kPerson);
  ASSERT_TRUE(ped);
  EXPECT_EQ(ped->num_points, 0);
  const Eigen::Vector3d at_scan2_in_frame1 = egoPose(1).inverse() * kPedestrian.centreAt(2 * kDt);
  EXPECT_LT((ped->centre - at_scan2_in_frame1).norm(), 0.1);
}

TEST(DetectBoxes, WindowIsClippedAtTheSequenceEnds) {
  const Scene s = makeScene({kCar, kPedestrian}, 3, {0, 2}, {2, 2}, 5, 4);
  // Centre 0 with 3 scans: scans 0 and 1 only, so the pedestrian of scan 2 is not there.
  const auto at0 = detectBoxes(s.scans, 0);
  ASSERT_EQ(at0.size(), 1u);
  EXPECT_EQ(at0[0].label, lbl::kCar);
  EXPECT_LT((at0[0].centre - truthIn(kCar, 0)).norm(), 0.1);
  // Centre 2: scans 1 and 2; both movers, in scan 2's frame.
  const auto at2 = detectBoxes(s.scans, 2);
  ASSERT_EQ(at2.size(), 2u);
  const core::Box3* ped = findLabel(at2, lbl::kPerson);
  ASSERT_TRUE(ped);
  EXPECT_LT((ped->centre - truthIn(kPedestrian, 2)).norm(), 0.1);
  EXPECT_EQ(ped->num_points, s.points_of[2][1]);
  // A 5-scan window around scan 0 reaches scan 2.
  DetectConfig five;
  five.window_scans = 5;
  EXPECT_EQ(detectBoxes(s.scans, 0, five).size(), 2u);
  // A one-scan sequence.
  const std::vector<MovingScan> single{s.scans[2]};
  EXPECT_EQ(detectBoxes(single, 0).size(), 2u);
}

TEST(DetectBoxes, MinimumSizeAndEmptyInput) {
  // A short, low object labelled car: grown to the car minimum, its near faces kept.
  const Mover stub{{12, 0, 0.3}, {5, 0}, {1.0, 1.0, 0.6}, lbl::kMovingCar};
  const Scene s = makeScene({stub}, 1, {0}, {0}, 0, 5);
  const auto boxes = detectBoxes(s.scans, 0);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_GE(boxes[0].size_lwh.x(), 3.5 - 1e-9);
  EXPECT_GE(boxes[0].size_lwh.y(), 1.5 - 1e-9);
  EXPECT_GE(boxes[0].size_lwh.z(), 1.3 - 1e-9);
  const Eigen::Vector3d truth = truthIn(stub, 0);
  EXPECT_GT(boxes[0].centre.head<2>().norm(), truth.head<2>().norm() + 0.5);  // grew away

  std::vector<MovingScan> empty(3);
  for (int k = 0; k < 3; ++k) empty[k].T_world_lidar = egoPose(k);
  EXPECT_TRUE(detectBoxes(empty, 1).empty());
}

TEST(DetectBoxes, RejectsInvalidInput) {
  std::vector<MovingScan> scans(2);
  EXPECT_THROW(detectBoxes(scans, 2), std::invalid_argument);
  DetectConfig even;
  even.window_scans = 2;
  EXPECT_THROW(detectBoxes(scans, 0, even), std::invalid_argument);
  scans[1].points_sensor.emplace_back(1, 2, 3);
  EXPECT_THROW(detectBoxes(scans, 0), std::invalid_argument);
}

}  // namespace
// Clusters without a movable label (out of every camera's view) are classed by their size.
TEST(DetectBoxes, UnlabelledClustersAreClassedByTheirSize) {
  Scene s = makeScene({kCar, kPedestrian}, 3, {0, 0}, {2, 2}, 0, 4);
  for (auto& scan : s.scans) std::fill(scan.labels.begin(), scan.labels.end(), 0);
  const auto boxes = detectBoxes(s.scans, 1);
  ASSERT_EQ(boxes.size(), 2u);
  const core::Box3* car = findLabel(boxes, lbl::kCar);
  const core::Box3* person = findLabel(boxes, lbl::kPerson);
  ASSERT_NE(car, nullptr);
  ASSERT_NE(person, nullptr);
  EXPECT_LT((person->centre - truthIn(kPedestrian, 1)).head<2>().norm(), 0.2);
  EXPECT_LT((car->centre - truthIn(kCar, 1)).head<2>().norm(), 0.2);
}

// An object far away returns a few points per scan: only the far pass (smaller clusters)
// boxes it.
TEST(DetectBoxes, FarObjectsFromTheSecondPass) {
  std::vector<MovingScan> scans(3);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j) {
      scans[k].points_sensor.emplace_back(150.f + 0.5f * j, 0.4f * k, 0.3f * j);
      scans[k].labels.push_back(lbl::kMovingCar);
    }
  const auto boxes = detectBoxes(scans, 1);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_NEAR(boxes[0].centre.x(), 151.0, 2.0);  // grown to the car's size away from the sensor
  EXPECT_EQ(boxes[0].label, lbl::kCar);
  DetectConfig near_only;
  near_only.far_range_m = 0;
  EXPECT_TRUE(detectBoxes(scans, 1, near_only).empty());
  // The same points at 50 m: the far pass does not apply.
  for (auto& scan : scans)
    for (auto& p : scan.points_sensor) p.x() -= 100.f;
  EXPECT_TRUE(detectBoxes(scans, 1).empty());
}

}  // namespace unilips::boxes
