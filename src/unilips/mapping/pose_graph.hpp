#pragma once
// Keyframe pose graph on SE(3), solved with Ceres: each node is T_world_node (unit quaternion on
// ceres::EigenQuaternionManifold + translation), each edge a measured relative pose
// T_from_to = inv(T_world_from) * T_world_to weighted by a 6x6 information matrix ordered
// [translation (m); rotation (rad)], the same order as core::logSE3. The first node is fixed.
#include <Eigen/Geometry>
#include <vector>

namespace unilips::mapping {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PoseGraphEdge {
  int from = 0;
  int to = 0;
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();
  // Inverse covariance of the residual [dt (m); 2 * vec(dq) (~rad)]; identity = 1 m / 1 rad.
  Matrix6d information = Matrix6d::Identity();
  bool robust = false;  // loop edges: wrapped in a Cauchy loss (PoseGraphConfig::loop_loss_scale)
};

struct PoseGraph {
  std::vector<Eigen::Isometry3d> nodes;  // T_world_node
  std::vector<PoseGraphEdge> edges;
};

struct PoseGraphConfig {
  int max_iterations = 100;  // Levenberg-Marquardt iterations
  // Cauchy scale of robust edges, in units of the whitened residual (sqrt of chi^2): a loop edge
  // whose whitened error exceeds this is progressively down-weighted.
  double loop_loss_scale = 1.0;
  // From an odometry-only start a correct loop edge carries the whole drift as its residual, which
  // a Cauchy loss would ignore: solve first without the losses, then again with them (so that
  // loops inconsistent with the rest lose their weight).
  bool robust_warm_start = true;
  int num_threads = 1;
};

struct PoseGraphSummary {
  double initial_cost = 0;  // 0.5 * sum of squared (robustified) whitened residuals
  double final_cost = 0;
  int iterations = 0;      // over both stages
  bool converged = false;  // Ceres reported a usable solution
};

// Optimises graph.nodes in place (node 0 held constant). Edges naming a missing node throw
// std::invalid_argument. A graph with no edges or fewer than two nodes is left unchanged.
PoseGraphSummary optimize(PoseGraph& graph, const PoseGraphConfig& config = {});

// Norm of the edge's whitened residual at the current nodes (sqrt of its chi^2).
double whitenedError(const PoseGraph& graph, const PoseGraphEdge& edge);

// Information matrix with standard deviations sigma_t_m (each translation axis) and
// sigma_r_rad (each rotation axis).
Matrix6d isotropicInformation(double sigma_t_m, double sigma_r_rad);

}  // namespace unilips::mapping
