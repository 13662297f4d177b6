#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "unilips/core/se3.hpp"

using namespace unilips::core;

TEST(Se3, ExpLogRoundTrip) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    Vector6d xi;
    for (int k = 0; k < 6; ++k) xi[k] = u(rng);
    xi.tail<3>() *= 0.9;  // keep the angle below pi so log is unique
    const Vector6d back = logSE3(expSE3(xi));
    EXPECT_LT((back - xi).norm(), 1e-9) << xi.transpose();
  }
}

TEST(Se3, ExpMatchesAngleAxisAndSmallAngles) {
  Vector6d xi;
  xi << 1, 2, 3, 0, 0, M_PI / 2;
  const Eigen::Isometry3d T = expSE3(xi);
  EXPECT_NEAR((T.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0,
              1e-12);
  // Pure translation for zero rotation.
  xi << 1, 2, 3, 0, 0, 0;
  EXPECT_NEAR((expSE3(xi).translation() - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-12);
  // Tiny rotation: the log stays accurate.
  xi << 0.1, 0, 0, 1e-9, 0, 0;
  EXPECT_NEAR((logSE3(expSE3(xi)) - xi).norm(), 0, 1e-12);
}

// The exponentials with one sin and cos are Eigen's AngleAxisd and the Jacobian's formula, to
// the bit, over angles from 1e-13 to 3 rad.
TEST(Se3, RotationFromSinCosIsAngleAxis) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-13.0, 0.5);
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d phi = std::pow(10.0, e(rng)) * dir;
    const double a = phi.norm();
    const Eigen::Matrix3d want = a < 1e-12 ? Eigen::Matrix3d(Eigen::Matrix3d::Identity() + hat(phi))
                                           : Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
    ASSERT_TRUE(expSO3(phi) == want) << phi.transpose();
    Vector6d xi;
    xi << u(rng), u(rng), u(rng), phi;
    const Eigen::Isometry3d T = expSE3(xi);
    ASSERT_TRUE(T.linear() == want);
    const Eigen::Matrix3d W = hat(phi);
    const Eigen::Matrix3d J =
        a < 1e-6 ? Eigen::Matrix3d(Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0)
                 : Eigen::Matrix3d(Eigen::Matrix3d::Identity() + (1.0 - std::cos(a)) / (a * a) * W +
                                   (a - std::sin(a)) / (a * a * a) * W * W);
    ASSERT_TRUE(T.translation() == J * xi.head<3>()) << phi.transpose();
    ASSERT_TRUE(leftJacobianSO3(phi) == J);
  }
}

TEST(Se3, InterpolationIsConstantTwist) {
  const Eigen::Isometry3d a = fromRollPitchYaw(0.1, -0.2, 0.3, {1, 2, 3});
  const Eigen::Isometry3d b = fromRollPitchYaw(0.2, 0.1, 1.3, {4, -2, 5});
  EXPECT_TRUE(interpolate(a, b, 0).isApprox(a, 1e-12));
  EXPECT_TRUE(interpolate(a, b, 1).isApprox(b, 1e-9));
  // Half-way twice equals the whole way.
  const Eigen::Isometry3d mid = interpolate(a, b, 0.5);
  const Eigen::Isometry3d step = a.inverse() * mid;
  EXPECT_TRUE((a * step * step).isApprox(b, 1e-9));
}

TEST(Se3, RollPitchYawOrder) {
  const Eigen::Isometry3d T = fromRollPitchYaw(0, 0, M_PI / 2, Eigen::Vector3d::Zero());
  EXPECT_NEAR((T * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  const Eigen::Isometry3d P = fromRollPitchYaw(0, M_PI / 2, 0, Eigen::Vector3d::Zero());
  EXPECT_NEAR((P * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
}
