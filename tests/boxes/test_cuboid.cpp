#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "unilips/core/labels.hpp"
#include "unilips/outputs/boxes/cuboid.hpp"

namespace unilips::boxes {
namespace {

using Points = std::vector<Eigen::Vector3f>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

core::Box3 makeBox(Eigen::Vector3d centre, Eigen::Vector3d lwh, double yaw) {
  core::Box3 b;
  b.centre = centre, b.size_lwh = lwh, b.yaw = yaw;
  return b;
}

// Box-frame axis directions of the four side faces and the top: +-length, +-width, +z.
Eigen::Vector3d faceNormal(const core::Box3& b, int face) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const Eigen::Vector3d u(c, s, 0), v(-s, c, 0);
  const Eigen::Vector3d normals[5] = {u, -u, v, -v, Eigen::Vector3d::UnitZ()};
  return normals[face];
}

// Uniform random points on the box's side faces and top; with a sensor, only on the faces
// that face it (a LiDAR's view).
Points surfacePoints(const core::Box3& b, int per_face, std::mt19937& rng,
                     const Eigen::Vector3d* sensor = nullptr) {
  std::uniform_real_distribution<double> r(-0.5, 0.5);
  const Eigen::Vector3d half = 0.5 * b.size_lwh;
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  Points out;
  for (int f = 0; f < 5; ++f) {
    const Eigen::Vector3d n = faceNormal(b, f);
    const Eigen::Vector3d face_centre = b.centre + (f < 2   ? half.x()
                                                    : f < 4 ? half.y()
                                                            : half.z()) *
                                                       n;
    if (sensor && n.dot(*sensor - face_centre) <= 0) continue;
    for (int i = 0; i < per_face; ++i) {
      Eigen::Vector3d local(2 * r(rng) * half.x(), 2 * r(rng) * half.y(), 2 * r(rng) * half.z());
      if (f < 2)
        local.x() = f == 0 ? half.x() : -half.x();
      else if (f < 4)
        local.y() = f == 2 ? half.y() : -half.y();
      else
        local.z() = half.z();
      const Eigen::Vector3d p(b.centre.x() + c * local.x() - s * local.y(),
                              b.centre.y() + s * local.x() + c * local.y(),
                              b.centre.z() + local.z());
      out.push_back(p.cast<float>());
    }
  }
  return out;
}

// Difference of two box yaws modulo a half turn, in [0, pi/2].
double yawError(double a, double b) {
  return std::abs(std::remainder(a - b, kPi));
}

void expectInYawRange(double yaw) {
  EXPECT_GT(yaw, -kPi / 2);
  EXPECT_LE(yaw, kPi / 2);
}

TEST(CuboidFit, RecoversRotatedBoxesFromSurfacePoints) {
  std::mt19937 rng(1);
  // Tolerances: 2000 random surface points per face leave the extreme points within a few mm
  // of the corners: centre and size 2 cm, yaw 0.5 deg.
  for (double yaw : {0.0, 0.3, -0.7, 1.2, -1.4, kPi / 2 - 0.01, -kPi / 2 + 0.02, kPi / 2}) {
    const core::Box3 truth = makeBox({12, -4, 0.8}, {4.5, 1.8, 1.6}, yaw);
    const core::Box3 fit = fitCuboid(surfacePoints(truth, 2000, rng));
    EXPECT_LT((fit.centre - truth.centre).norm(), 0.02) << yaw;
    EXPECT_LT((fit.size_lwh - truth.size_lwh).cwiseAbs().maxCoeff(), 0.02) << yaw;
    EXPECT_LT(yawError(fit.yaw, yaw), 0.5 * kDeg) << yaw;
    expectInYawRange(fit.yaw);
  }
}

TEST(CuboidFit, LShapedPartialViewGivesTheFullFootprint) {
  std::mt19937 rng(2);
  const Eigen::Vector3d sensor(0, 0, 1.7);
  // A 2.0 x 1.8 footprint seen corner-on: PCA of the L points along its diagonal.
  const core::Box3 truth = makeBox({10, 6, 0.75}, {2.0, 1.8, 1.5}, 0.9);
  const Points pts = surfacePoints(truth, 2000, rng, &sensor);
  const core::Box3 fit = fitCuboid(pts);
  EXPECT_LT((fit.centre - truth.centre).norm(), 0.03);
  EXPECT_LT((fit.size_lwh - truth.size_lwh).cwiseAbs().maxCoeff(), 0.03);
  EXPECT_LT(yawError(fit.yaw, truth.yaw), 0.5 * kDeg);
  // Without the search (PCA alone) the yaw is far off: the search is what recovers it.
  CuboidConfig pca_only;
  pca_only.yaw_search_deg = 0;
  EXPECT_GT(yawError(fitCuboid(pts, pca_only).yaw, truth.yaw), 10 * kDeg);
}

// Two sides and no top (the sensor below the roof): the hull is a right triangle, whose
// rectangles along the legs and along the hypotenuse have the same area; closeness decides.
TEST(CuboidFit, LShapeWithoutTopIsNotTakenAlongItsDiagonal) {
  std::mt19937 rng(4);
  const Eigen::Vector3d sensor(0, 0, 1.0);
  for (double yaw : {0.2, 0.5, -1.1}) {  // both a length and a width side face the sensor
    const core::Box3 truth = makeBox({9, -5, 0.9}, {4.2, 1.8, 1.8}, yaw);
    const core::Box3 fit = fitCuboid(surfacePoints(truth, 800, rng, &sensor));
    EXPECT_LT((fit.centre.head<2>() - truth.centre.head<2>()).norm(), 0.03) << yaw;
    EXPECT_LT((fit.size_lwh - truth.size_lwh).head<2>().cwiseAbs().maxCoeff(), 0.03) << yaw;
    EXPECT_LT(yawError(fit.yaw, truth.yaw), 0.5 * kDeg) << yaw;
  }
}

TEST(CuboidFit, LongCarSeenFromBehindAndSide) {
  std::mt19937 rng(3);
  const Eigen::Vector3d sensor(0, 0, 1.7);
  const core::Box3 truth = makeBox({-15, 8, 0.8}, {4.6, 1.9, 1.6}, -0.4);
  const core::Box3 fit = fitCuboid(surfacePoints(truth, 1500, rng, &sensor));
  EXPECT_LT((fit.centre - truth.centre).norm(), 0.03);
  EXPECT_LT((fit.size_lwh - truth.size_lwh).cwiseAbs().maxCoeff(), 0.03);
  EXPECT_LT(yawError(fit.yaw, truth.yaw), 0.5 * kDeg);
}

TEST(CuboidFit, DegenerateInputs) {
  const core::Box3 empty = fitCuboid({});
  EXPECT_EQ(empty.size_lwh, Eigen::Vector3d::Zero());

  const core::Box3 one = fitCuboid({Eigen::Vector3f(3, 4, 5)});
  EXPECT_LT((one.centre - Eigen::Vector3d(3, 4, 5)).norm(), 1e-6);
  EXPECT_LT(one.size_lwh.norm(), 1e-9);

  const core::Box3 two = fitCuboid({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(3, 4, 1)});
  EXPECT_LT((two.centre - Eigen::Vector3d(1.5, 2, 0.5)).norm(), 1e-6);
  EXPECT_NEAR(two.size_lwh.x(), 5, 1e-5);
  EXPECT_NEAR(two.size_lwh.y(), 0, 1e-5);
  EXPECT_NEAR(two.size_lwh.z(), 1, 1e-6);
  EXPECT_LT(yawError(two.yaw, std::atan2(4, 3)), 1e-5);

  Points line;  // collinear in x/y at yaw -1.3, spread in z
  for (int i = 0; i < 10; ++i)
    line.emplace_back(0.3f * i * std::cos(-1.3f), 0.3f * i * std::sin(-1.3f), 0.1f * (i % 3));
  const core::Box3 l = fitCuboid(line);
  EXPECT_NEAR(l.size_lwh.x(), 2.7, 1e-5);
  EXPECT_NEAR(l.size_lwh.y(), 0, 1e-5);
  EXPECT_NEAR(l.size_lwh.z(), 0.2, 1e-6);
  EXPECT_LT(yawError(l.yaw, -1.3), 1e-5);
  expectInYawRange(l.yaw);

  const core::Box3 vertical = fitCuboid({Eigen::Vector3f(1, 1, 0), Eigen::Vector3f(1, 1, 2)});
  EXPECT_LT(vertical.size_lwh.head<2>().norm(), 1e-9);
  EXPECT_NEAR(vertical.size_lwh.z(), 2, 1e-6);
  EXPECT_NEAR(vertical.centre.z(), 1, 1e-6);

  CuboidConfig bad;
  bad.yaw_step_deg = 0;
  EXPECT_THROW(fitCuboid(line, bad), std::invalid_argument);
}

// The near face along each axis stays; the far face moves out.
TEST(CuboidMinimumSize, GrowsAwayFromTheSensor) {
  core::Box3 b = makeBox({10, 0, 0.5}, {1, 1, 1}, 0);
  enforceMinimumSize(b, {0, 3, 1.7}, {3, 2, 1.5});
  EXPECT_NEAR(b.centre.x() - 1.5, 9.5, 1e-12);   // near face x = 9.5 kept, far face 12.5
  EXPECT_NEAR(b.centre.y() + 1.0, 0.5, 1e-12);   // sensor at +y: the +y face (0.5) stays
  EXPECT_NEAR(b.centre.z() + 0.75, 1.0, 1e-12);  // sensor above: the top (1.0) stays
  EXPECT_EQ(b.size_lwh, Eigen::Vector3d(3, 2, 1.5));
  EXPECT_EQ(b.yaw, 0);

  // Behind the sensor and rotated a quarter turn: the length axis is y; its near face is at
  // y = -9.5 (box at y = -10, sensor at the origin), so the box grows toward -y.
  core::Box3 r = makeBox({0, -10, 0}, {1, 1, 1}, kPi / 2);
  enforceMinimumSize(r, Eigen::Vector3d::Zero(), {3, 1, 1});
  EXPECT_NEAR(r.centre.y(), -11, 1e-9);
  EXPECT_NEAR(r.centre.x(), 0, 1e-9);
  EXPECT_NEAR(r.size_lwh.x(), 3, 1e-12);

  // Sensor on a mid-plane: both faces move by half.
  core::Box3 m = makeBox({5, 0, 0}, {2, 0.5, 1}, 0);
  enforceMinimumSize(m, Eigen::Vector3d::Zero(), {1, 1.5, 0});
  EXPECT_NEAR(m.centre.y(), 0, 1e-12);
  EXPECT_EQ(m.size_lwh, Eigen::Vector3d(2, 1.5, 1));  // length above its minimum: unchanged
}

TEST(CuboidMinimumSize, KeepsLengthAtLeastWidth) {
  core::Box3 b = makeBox({10, 0, 0}, {1, 0.5, 1}, 0);
  enforceMinimumSize(b, Eigen::Vector3d::Zero(), {0.4, 2, 0});
  EXPECT_EQ(b.size_lwh, Eigen::Vector3d(2, 1, 1));
  EXPECT_LT(yawError(b.yaw, kPi / 2), 1e-12);
  expectInYawRange(b.yaw);
  EXPECT_NEAR(b.centre.y(), 0, 1e-12);  // sensor on the box's x axis: width grew both ways
}

TEST(CuboidMinimumSize, PerClassMinimumSizes) {
  namespace lbl = core::label;
  EXPECT_EQ(minimumSizeFor(lbl::kCar), Eigen::Vector3d(3.5, 1.5, 1.3));
  EXPECT_EQ(minimumSizeFor(lbl::kMovingCar), minimumSizeFor(lbl::kCar));
  EXPECT_EQ(minimumSizeFor(lbl::kMovingPerson), Eigen::Vector3d(0.4, 0.4, 1.2));
  EXPECT_EQ(minimumSizeFor(lbl::kBicycle), minimumSizeFor(lbl::kMovingBicyclist));
  for (uint16_t id : {lbl::kTruck, lbl::kBus, lbl::kOtherVehicle, lbl::kMotorcyclist}) {
    const Eigen::Vector3d m = minimumSizeFor(id);
    EXPECT_GT(m.minCoeff(), 0) << id;
    EXPECT_GE(m.x(), m.y()) << id;
  }
  EXPECT_GT(minimumSizeFor(lbl::kBus).x(), minimumSizeFor(lbl::kTruck).x());
  EXPECT_EQ(minimumSizeFor(lbl::kBuilding), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace unilips::boxes
