// Pose graph: a square loop with drifted odometry edges, closed by loop edges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "unilips/core/se3.hpp"
#include "unilips/mapping/pose_graph.hpp"

using namespace unilips;
using mapping::PoseGraph;

namespace {

// 33 poses around a 20 m square, 2.5 m apart, turning left at each corner; the last one is
// back at the start.
std::vector<Eigen::Isometry3d> squareTruth() {
  std::vector<Eigen::Isometry3d> poses;
  for (int side = 0; side < 4; ++side)
    for (int j = 0; j < 8; ++j) {
      const double yaw = side * M_PI / 2;
      const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
      const Eigen::Vector2d corners[4] = {{0, 0}, {20, 0}, {20, 20}, {0, 20}};
      const Eigen::Vector2d xy = corners[side] + 2.5 * j * dir;
      poses.push_back(core::fromRollPitchYaw(0, 0, yaw, Eigen::Vector3d(xy.x(), xy.y(), 0)));
    }
  poses.push_back(poses.front());
  return poses;
}

double positionRmse(const std::vector<Eigen::Isometry3d>& a,
                    const std::vector<Eigen::Isometry3d>& b) {
  double sq = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sq += (a[i].translation() - b[i].translation()).squaredNorm();
  return std::sqrt(sq / a.size());
}

// Odometry edges with a yaw bias of 0.01 rad, a 2 % scale error, a 1 cm z drift and noise;
// nodes initialised by chaining them.
PoseGraph driftedGraph(const std::vector<Eigen::Isometry3d>& truth) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0, 0.005);
  PoseGraph g;
  g.nodes.push_back(truth.front());
  const auto info = mapping::isotropicInformation(0.05, 0.01);
  for (std::size_t i = 1; i < truth.size(); ++i) {
    Eigen::Isometry3d rel = truth[i - 1].inverse() * truth[i];
    rel.translation() *= 1.02;
    rel.translation() += Eigen::Vector3d(n(rng), n(rng), 0.01);
    rel = rel * core::fromRollPitchYaw(n(rng), n(rng), 0.01 + n(rng), Eigen::Vector3d::Zero());
    g.nodes.push_back(g.nodes.back() * rel);
    g.edges.push_back({int(i) - 1, int(i), rel, info, false});
  }
  return g;
}

}  // namespace

TEST(PoseGraph, SquareLoopClosedByOneExactEdge) {
  const auto truth = squareTruth();
  PoseGraph g = driftedGraph(truth);
  const int last = static_cast<int>(truth.size()) - 1;
  g.edges.push_back({0, last, truth[0].inverse() * truth[last],
                     mapping::isotropicInformation(0.01, 0.001), true});
  const double before = positionRmse(g.nodes, truth);
  const double end_before = (g.nodes.back().translation() - truth.back().translation()).norm();
  const auto summary = mapping::optimize(g);
  const double after = positionRmse(g.nodes, truth);
  const double end_after = (g.nodes.back().translation() - truth.back().translation()).norm();
  std::printf("pose graph square: RMSE %.3f -> %.3f m, end point %.3f -> %.3f m, %d iterations\n",
              before, after, end_before, end_after, summary.iterations);
  ASSERT_TRUE(summary.converged);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_GT(before, 1.0);
  EXPECT_LT(after, 0.25 * before);
  EXPECT_LT(end_after, 0.05);
  EXPECT_TRUE(g.nodes.front().isApprox(truth.front(), 1e-12));  // the first pose is fixed
  EXPECT_LT(mapping::whitenedError(g, g.edges.back()), 1.0);
}

TEST(PoseGraph, CauchyLossDownweightsAWrongLoop) {
  const auto truth = squareTruth();
  const int last = static_cast<int>(truth.size()) - 1;
  const auto loop_info = mapping::isotropicInformation(0.02, 0.002);
  auto run = [&](bool robust, bool with_outlier) {
    PoseGraph g = driftedGraph(truth);
    for (int k = 0; k < 3; ++k)  // three correct loops at the start/end
      g.edges.push_back(
          {k, last - 2 + k, truth[k].inverse() * truth[last - 2 + k], loop_info, robust});
    if (with_outlier)  // a false loop: node 16 (opposite corner) claimed 3 m from node 0
      g.edges.push_back(
          {0, 16, core::fromRollPitchYaw(0, 0, M_PI, Eigen::Vector3d(3, 0, 0)), loop_info, robust});
    EXPECT_TRUE(mapping::optimize(g).converged);
    return positionRmse(g.nodes, truth);
  };
  const double clean = run(true, false), l2 = run(false, true), cauchy = run(true, true);
  std::printf("pose graph with a false loop: clean %.3f m, L2 %.3f m, Cauchy %.3f m\n", clean, l2,
              cauchy);
  EXPECT_LT(cauchy, 0.5 * l2);
  EXPECT_LT(cauchy, clean + 0.2);
}

TEST(PoseGraph, RejectsBadEdges) {
  PoseGraph g;
  g.nodes.assign(2, Eigen::Isometry3d::Identity());
  g.edges.push_back({0, 2, Eigen::Isometry3d::Identity(), mapping::Matrix6d::Identity(), false});
  EXPECT_THROW(mapping::optimize(g), std::invalid_argument);
}
