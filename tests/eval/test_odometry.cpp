#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "unilips/core/se3.hpp"
#include "unilips/eval/odometry.hpp"

namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using unilips::core::fromRollPitchYaw;
using unilips::eval::alignSE3;
using unilips::eval::evaluateOdometry;
using unilips::eval::OdometryEvalConfig;
using Poses = std::vector<Isometry3d>;

constexpr double kDeg = 180.0 / std::numbers::pi;
// r_err uses the devkit's acos(trace) formula, which resolves angles near 0 only to ~1e-8 rad:
// a zero rotation error reads as up to ~1e-8 deg/m.
constexpr double kZeroRotTol = 1e-7;  // deg/m

Isometry3d translation(double x, double y, double z) {
  Isometry3d T = Isometry3d::Identity();
  T.translation() = Vector3d(x, y, z);
  return T;
}

// A wiggly 3D path of n frames, 1 m per frame (~n m long), starting at identity.
Poses curvyPath(int n) {
  Poses g{Isometry3d::Identity()};
  for (int k = 1; k < n; ++k)
    g.push_back(g.back() * fromRollPitchYaw(0.002 * std::sin(0.05 * k), 0.001 * std::cos(0.03 * k),
                                            0.01 * std::sin(0.01 * k), Vector3d(1.0, 0.0, 0.0)));
  return g;
}

// Straight path along x with frame spacing `step` m.
Poses straightPath(int n, double step) {
  Poses g;
  for (int k = 0; k < n; ++k) g.push_back(translation(k * step, 0.0, 0.0));
  return g;
}

TEST(EvaluateOdometry, IdentityEstimateGivesZeros) {
  const Poses gt = curvyPath(900);
  const auto e = evaluateOdometry(gt, gt);
  EXPECT_GT(e.path_length_m, 800.0);
  EXPECT_EQ(e.per_length.size(), 8u);
  EXPECT_GT(e.segments, 0);
  EXPECT_NEAR(e.t_rel_pct, 0.0, 1e-9);
  EXPECT_NEAR(e.r_rel_deg_per_m, 0.0, kZeroRotTol);
  for (const auto& s : e.per_length) {
    EXPECT_NEAR(s.t_err_pct, 0.0, 1e-9);
    EXPECT_NEAR(s.r_err_deg_per_m, 0.0, kZeroRotTol);
  }
  EXPECT_NEAR(e.ate_m, 0.0, 1e-9);
  EXPECT_NEAR(e.ate_rot_deg_unaligned, 0.0, 1e-9);
  EXPECT_NEAR(e.final_drift_pct, 0.0, 1e-9);
}

TEST(EvaluateOdometry, ConstantRigidOffsetIsInvisibleAfterAlignment) {
  const Poses gt = curvyPath(900);
  const Isometry3d T = fromRollPitchYaw(0.1, -0.2, 0.7, Vector3d(5.0, -3.0, 2.0));
  Poses est;
  for (const auto& g : gt) est.push_back(T * g);
  const auto e = evaluateOdometry(est, gt);
  EXPECT_NEAR(e.ate_m, 0.0, 1e-9);
  EXPECT_NEAR(e.t_rel_pct, 0.0, 1e-9);
  EXPECT_NEAR(e.r_rel_deg_per_m, 0.0, kZeroRotTol);
  EXPECT_NEAR(e.final_drift_pct, 0.0, 1e-9);  // first poses are made to coincide
  // Unaligned rotation error: inv(G) T G has the rotation angle of T at every frame.
  const double angle_deg = Eigen::AngleAxisd(T.linear()).angle() * kDeg;
  EXPECT_NEAR(e.ate_rot_deg_unaligned, angle_deg, 1e-9);
}

TEST(EvaluateOdometry, ScaleDriftGivesOnePercent) {
  // Spacing 1 + 1e-7 m: the first j past path(i) + L is exactly i + L, so the segment spans
  // L (1 + 1e-7) m and t_err = 0.01 (1 + 1e-7) for every segment.
  const int n = 901;
  const Poses gt = straightPath(n, 1.0 + 1e-7);
  Poses est;
  for (const auto& g : gt) est.push_back(translation(1.01 * g.translation().x(), 0.0, 0.0));
  const auto e = evaluateOdometry(est, gt);
  ASSERT_EQ(e.per_length.size(), 8u);
  int expected_segments = 0;
  for (int m = 1; m <= 8; ++m) {
    const auto& s = e.per_length[m - 1];
    EXPECT_DOUBLE_EQ(s.length_m, 100.0 * m);
    EXPECT_EQ(s.count, n - 100 * m);
    EXPECT_NEAR(s.t_err_pct, 1.0, 1e-6);
    EXPECT_NEAR(s.r_err_deg_per_m, 0.0, 1e-12);
    expected_segments += n - 100 * m;
  }
  EXPECT_EQ(e.segments, expected_segments);
  EXPECT_NEAR(e.t_rel_pct, 1.0, 1e-6);
  EXPECT_NEAR(e.r_rel_deg_per_m, 0.0, 1e-12);
  EXPECT_NEAR(e.final_drift_pct, 1.0, 1e-9);

  // The devkit's every-10th-frame starts: i = 0, 10, ..., while i + 100 m fits.
  OdometryEvalConfig devkit;
  devkit.step_frames = 10;
  const auto d = evaluateOdometry(est, gt, devkit);
  EXPECT_EQ(d.per_length[0].count, 81);  // i = 0..800
  EXPECT_EQ(d.per_length[7].count, 11);  // i = 0..100
  EXPECT_NEAR(d.t_rel_pct, 1.0, 1e-6);
}

TEST(EvaluateOdometry, ScaleDriftAteThreePoints) {
  // GT x = 0, 1, 2; estimate x = 0, 1.01, 2.02. Best rigid fit: shift by the centroid difference
  // (1.01 -> 1); residuals 0.01, 0, 0.01 -> RMSE = 0.01 sqrt(2/3).
  const Poses gt = straightPath(3, 1.0);
  const Poses est{translation(0, 0, 0), translation(1.01, 0, 0), translation(2.02, 0, 0)};
  const auto e = evaluateOdometry(est, gt);
  EXPECT_NEAR(e.ate_m, 0.01 * std::sqrt(2.0 / 3.0), 1e-9);
  EXPECT_NEAR(e.final_drift_pct, 100.0 * 0.02 / 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(e.path_length_m, 2.0);
  EXPECT_EQ(e.segments, 0);  // 2 m path: even the short lengths (10, 20, 50 m) do not fit
  EXPECT_TRUE(e.per_length.empty());
}

TEST(EvaluateOdometry, YawDriftHandComputed) {
  // GT straight along x, 1 m per frame (exact), 301 frames; the estimate keeps the positions and
  // turns delta per frame: R_E = Rz(-(j - i) delta). The first j past path(i) + L is i + L + 1
  // (path(i + L) == path(i) + L exactly is not past), so r_err = (L + 1) delta / L.
  const int n = 301;
  const double delta = 0.001;  // rad per frame
  const Poses gt = straightPath(n, 1.0);
  Poses est;
  for (int k = 0; k < n; ++k) est.push_back(fromRollPitchYaw(0, 0, k * delta, gt[k].translation()));
  OdometryEvalConfig cfg;
  cfg.lengths_m = {100, 200};
  const auto e = evaluateOdometry(est, gt, cfg);
  ASSERT_EQ(e.per_length.size(), 2u);
  EXPECT_EQ(e.per_length[0].count, 200);  // i = 0..199 (j = i + 101 <= 300)
  EXPECT_EQ(e.per_length[1].count, 100);  // i = 0..99 (j = i + 201 <= 300)
  const double r100 = 101.0 * delta / 100.0 * kDeg, r200 = 201.0 * delta / 200.0 * kDeg;
  EXPECT_NEAR(e.per_length[0].r_err_deg_per_m, r100, 1e-9);
  EXPECT_NEAR(e.per_length[1].r_err_deg_per_m, r200, 1e-9);
  EXPECT_NEAR(e.r_rel_deg_per_m, (200.0 * r100 + 100.0 * r200) / 300.0, 1e-9);
  EXPECT_EQ(e.segments, 300);
  // Unaligned rotation RMSE: angle k delta at frame k -> sqrt(sum k^2 / n) delta.
  const double sum_k2 = 300.0 * 301.0 * 601.0 / 6.0;
  EXPECT_NEAR(e.ate_rot_deg_unaligned, std::sqrt(sum_k2 / n) * delta * kDeg, 1e-9);
  EXPECT_NEAR(e.ate_m, 0.0, 1e-9);  // positions are exact
}

TEST(EvaluateOdometry, ShortLengthRule) {
  // 60 m path: no 100 m segment fits, so 10, 20, 50 m are evaluated.
  const auto shortlog = evaluateOdometry(straightPath(61, 1.0), straightPath(61, 1.0));
  ASSERT_EQ(shortlog.per_length.size(), 3u);
  EXPECT_DOUBLE_EQ(shortlog.per_length[0].length_m, 10.0);
  EXPECT_DOUBLE_EQ(shortlog.per_length[1].length_m, 20.0);
  EXPECT_DOUBLE_EQ(shortlog.per_length[2].length_m, 50.0);
  EXPECT_EQ(shortlog.per_length[2].count, 10);  // i = 0..9, j = i + 51
  OdometryEvalConfig off;
  off.add_short_lengths = false;
  EXPECT_EQ(evaluateOdometry(straightPath(61, 1.0), straightPath(61, 1.0), off).segments, 0);
  // 150 m path: 100 m fits, the short lengths stay out (devkit comparability).
  const auto mid = evaluateOdometry(straightPath(151, 1.0), straightPath(151, 1.0));
  ASSERT_EQ(mid.per_length.size(), 1u);
  EXPECT_DOUBLE_EQ(mid.per_length[0].length_m, 100.0);
}

TEST(EvaluateOdometry, InvalidInputs) {
  EXPECT_THROW(evaluateOdometry(straightPath(3, 1.0), straightPath(4, 1.0)), std::invalid_argument);
  OdometryEvalConfig bad;
  bad.step_frames = 0;
  EXPECT_THROW(evaluateOdometry(straightPath(3, 1.0), straightPath(3, 1.0), bad),
               std::invalid_argument);
  const auto empty = evaluateOdometry({}, {});
  EXPECT_EQ(empty.segments, 0);
  EXPECT_DOUBLE_EQ(empty.ate_m, 0.0);
  EXPECT_DOUBLE_EQ(empty.path_length_m, 0.0);
}

TEST(AlignSE3, RecoversRandomTransform) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<Vector3d> src, dst;
  const Isometry3d T = fromRollPitchYaw(0.4, -0.3, 2.5, Vector3d(10.0, -4.0, 1.5));
  for (int i = 0; i < 50; ++i) {
    src.emplace_back(u(rng), u(rng), u(rng));
    dst.push_back(T * src.back());
  }
  const Isometry3d A = alignSE3(src, dst);
  EXPECT_LT((A.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(A.linear().determinant(), 1.0, 1e-12);
}

TEST(AlignSE3, ReflectionCases) {
  // Coplanar points: the cross-covariance has rank 2 and the sign of the third singular vector is
  // arbitrary, so V U^T may be a reflection; the fix must still recover the rotation.
  const Isometry3d T = fromRollPitchYaw(-0.6, 0.2, -1.3, Vector3d(-2.0, 7.0, 0.5));
  std::vector<Vector3d> src, dst;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) {
      src.emplace_back(1.5 * i - 3.0, 2.0 * j - 3.0, 0.0);
      dst.push_back(T * src.back());
    }
  const Isometry3d A = alignSE3(src, dst);
  EXPECT_LT((A.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-9);

  // Mirrored target (z -> -z of a non-planar set): the best orthogonal map is the mirror, which
  // is not a rotation; the result must be a proper rotation.
  std::vector<Vector3d> s2, d2;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 30; ++i) {
    s2.emplace_back(u(rng), u(rng), 3.0 * u(rng));
    d2.emplace_back(s2.back().x(), s2.back().y(), -s2.back().z());
  }
  const Isometry3d M = alignSE3(s2, d2);
  EXPECT_NEAR(M.linear().determinant(), 1.0, 1e-9);
  EXPECT_LT((M.linear().transpose() * M.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
}

TEST(AlignSE3, EdgeCases) {
  EXPECT_THROW(alignSE3({Vector3d::Zero()}, {}), std::invalid_argument);
  EXPECT_TRUE(alignSE3({}, {}).isApprox(Isometry3d::Identity()));
  const Isometry3d one = alignSE3({Vector3d(1, 2, 3)}, {Vector3d(4, 4, 4)});
  EXPECT_LT((one.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((one.translation() - Vector3d(3, 2, 1)).norm(), 1e-12);
}

}  // namespace
