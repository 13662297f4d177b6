#pragma once
// Keyframe pose graph on SE(3), solved with Ceres: each node is T_world_node (unit quaternion on
// ceres::EigenQuaternionManifold + translation), each edge a measured relative pose
// T_from_to = inv(T_world_from) * T_world_to weighted by a 6x6 information matrix ordered
// [translation (m); rotation (rad)], the same order as core::logSE3. The first node is fixed.
//
// Optionally LiDAR-inertial (PoseGraph::inertial, used when it has edges): every node also has
// a velocity and an IMU bias, the world a gravity direction, and IMU preintegration residuals
// (inertial_factor.hpp) tie consecutive nodes, bias random-walk residuals their biases, and a
// prior the first bias of each run of inertial edges. The velocities, biases and gravity are
// first fitted with the poses held constant (the inertial initialisation), then everything is
// solved together.
#include <Eigen/Geometry>
#include <vector>

#include "unilips/core/imu.hpp"
#include "unilips/mapping/imu_preintegration.hpp"
#include "unilips/mapping/inertial_factor.hpp"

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

struct InertialEdge {
  int from = 0;
  int to = 0;
  PreintegratedImu pre;  // IMU samples between the two nodes' times
};

struct InertialStates {
  Eigen::Isometry3d T_lidar_imu = Eigen::Isometry3d::Identity();  // nodes are LiDAR poses
  std::vector<Eigen::Vector3d> velocities;  // per node: IMU velocity in the world, m/s
  std::vector<ImuBias> biases;              // per node
  Eigen::Vector3d gravity_dir = -Eigen::Vector3d::UnitZ();  // unit vector in the world
  double gravity_m_s2 = core::kGravity_m_s2;                // its magnitude, held fixed
  bool estimate_gravity = true;          // refine the direction (2 DoF); false: held as given
  ImuNoiseModel noise;                   // its bias walks weight the bias random-walk residuals
  InertialFloor floor;                   // added to each preintegration covariance
  double bias_prior_gyro_rad_s = 0.005;  // prior of the first bias around `bias_prior`, 1 sigma
  double bias_prior_accel_m_s2 = 0.2;
  ImuBias bias_prior;
  std::vector<InertialEdge> edges;  // empty: a plain pose graph
};

struct PoseGraph {
  std::vector<Eigen::Isometry3d> nodes;  // T_world_node
  std::vector<PoseGraphEdge> edges;
  InertialStates inertial;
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
  // With inertial edges: fit velocities, biases and gravity to the initial poses first.
  bool inertial_initialisation = true;
  int num_threads = 1;
};

struct PoseGraphSummary {
  double initial_cost = 0;  // 0.5 * sum of squared (robustified) whitened residuals
  double final_cost = 0;
  int iterations = 0;      // over both stages
  bool converged = false;  // Ceres reported a usable solution
};

// Optimises graph.nodes (and the inertial states) in place (node 0 held constant). Edges naming
// a missing node, or inertial states not sized like the nodes, throw std::invalid_argument. A graph
// with no edges or fewer than two nodes is left unchanged.
PoseGraphSummary optimize(PoseGraph& graph, const PoseGraphConfig& config = {});

// Norm of the edge's whitened residual at the current nodes (sqrt of its chi^2).
double whitenedError(const PoseGraph& graph, const PoseGraphEdge& edge);

// Information matrix with standard deviations sigma_t_m (each translation axis) and
// sigma_r_rad (each rotation axis).
Matrix6d isotropicInformation(double sigma_t_m, double sigma_r_rad);

}  // namespace unilips::mapping
