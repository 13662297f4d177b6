#include "unilips/mapping/pose_graph.hpp"

#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/sphere_manifold.h>

#include <algorithm>
#include <stdexcept>

namespace unilips::mapping {
namespace {

// Relative-pose residual of the Ceres pose_graph_3d example: with the estimate
// T_ab = inv(T_a) T_b and the measurement M, r = sqrt_info * [t_ab - t_M; 2 vec(q_M * conj(q_ab))].
struct RelativePoseError {
  RelativePoseError(const Eigen::Isometry3d& measured, const Matrix6d& sqrt_information)
      : t_m(measured.translation()),
        q_m(Eigen::Quaterniond(measured.rotation())),
        sqrt_info(sqrt_information) {}

  template <typename T>
  bool operator()(const T* qa_p, const T* ta_p, const T* qb_p, const T* tb_p, T* res_p) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qa(qa_p), qb(qb_p);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(ta_p), tb(tb_p);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    const Eigen::Quaternion<T> q_ab = qa_inv * qb;
    const Eigen::Matrix<T, 3, 1> t_ab = qa_inv * (tb - ta);
    const Eigen::Quaternion<T> dq = q_m.template cast<T>() * q_ab.conjugate();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> res(res_p);
    res.template head<3>() = t_ab - t_m.template cast<T>();
    res.template tail<3>() = T(2.0) * dq.vec();
    res.applyOnTheLeft(sqrt_info.template cast<T>());
    return true;
  }

  Eigen::Vector3d t_m;
  Eigen::Quaterniond q_m;
  Matrix6d sqrt_info;
};

// Upper-triangular L^T with L L^T = information, so that r^T I r = |L^T r|^2.
Matrix6d sqrtInformation(const Matrix6d& information) {
  const Eigen::LLT<Matrix6d> llt(0.5 * (information + information.transpose()));
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("pose graph: information matrix is not positive definite");
  return llt.matrixU();
}

// Parameter storage: quaternion (x y z w, Eigen's memory order) and translation per node, and
// the inertial states ([bg; ba] per node).
struct Parameters {
  std::vector<Eigen::Quaterniond> q;
  std::vector<Eigen::Vector3d> t, v;
  std::vector<Eigen::Matrix<double, 6, 1>> b;
  Eigen::Vector3d u = -Eigen::Vector3d::UnitZ();
};

void addInertial(ceres::Problem& problem, const InertialStates& in, Parameters& p) {
  std::vector<bool> has_prior(p.q.size(), false), is_target(p.q.size(), false);
  for (const auto& e : in.edges) is_target[e.to] = true;
  for (const auto& e : in.edges) {
    problem.AddResidualBlock(inertialCost(e.pre, in.T_lidar_imu, in.gravity_m_s2,
                                          inertialSqrtInformation(e.pre, in.floor)),
                             nullptr, p.q[e.from].coeffs().data(), p.t[e.from].data(),
                             p.v[e.from].data(), p.b[e.from].data(), p.q[e.to].coeffs().data(),
                             p.t[e.to].data(), p.v[e.to].data(), p.u.data());
    problem.AddResidualBlock(biasWalkCost(e.pre.dt_s, in.noise), nullptr, p.b[e.from].data(),
                             p.b[e.to].data());
    if (!is_target[e.from] && !has_prior[e.from]) {  // the first bias of a run of edges
      has_prior[e.from] = true;
      problem.AddResidualBlock(
          biasPriorCost(in.bias_prior, in.bias_prior_gyro_rad_s, in.bias_prior_accel_m_s2), nullptr,
          p.b[e.from].data());
    }
  }
  problem.SetManifold(p.u.data(), new ceres::SphereManifold<3>);
  if (!in.estimate_gravity) problem.SetParameterBlockConstant(p.u.data());
}

// Builds and solves the problem (node 0 held constant; all poses when poses_fixed, then with the
// inertial residuals only).
ceres::Solver::Summary solve(const PoseGraph& graph, Parameters& p, const PoseGraphConfig& config,
                             bool with_loss, bool poses_fixed) {
  ceres::Problem problem;
  auto& q = p.q;
  auto& t = p.t;
  if (!poses_fixed) {
    for (const auto& e : graph.edges) {
      auto* cost = new ceres::AutoDiffCostFunction<RelativePoseError, 6, 4, 3, 4, 3>(
          new RelativePoseError(e.T_from_to, sqrtInformation(e.information)));
      ceres::LossFunction* loss =
          with_loss && e.robust ? new ceres::CauchyLoss(config.loop_loss_scale) : nullptr;
      problem.AddResidualBlock(cost, loss, q[e.from].coeffs().data(), t[e.from].data(),
                               q[e.to].coeffs().data(), t[e.to].data());
    }
  }
  if (!graph.inertial.edges.empty()) addInertial(problem, graph.inertial, p);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!problem.HasParameterBlock(q[i].coeffs().data())) continue;  // skip isolated nodes
    problem.SetManifold(q[i].coeffs().data(), new ceres::EigenQuaternionManifold);
    if (i == 0 || poses_fixed) {
      problem.SetParameterBlockConstant(q[i].coeffs().data());
      problem.SetParameterBlockConstant(t[i].data());
    }
  }
  ceres::Solver::Options options;
  options.max_num_iterations = config.max_iterations;
  options.num_threads = config.num_threads;
  options.linear_solver_type =
      ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
              ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)
          ? ceres::SPARSE_NORMAL_CHOLESKY
          : ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(options, &problem, &s);
  return s;
}

}  // namespace

Matrix6d isotropicInformation(double sigma_t_m, double sigma_r_rad) {
  Matrix6d info = Matrix6d::Zero();
  info.diagonal().head<3>().setConstant(1.0 / (sigma_t_m * sigma_t_m));
  info.diagonal().tail<3>().setConstant(1.0 / (sigma_r_rad * sigma_r_rad));
  return info;
}

double whitenedError(const PoseGraph& graph, const PoseGraphEdge& edge) {
  const Eigen::Isometry3d& a = graph.nodes.at(edge.from);
  const Eigen::Isometry3d& b = graph.nodes.at(edge.to);
  const Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
  const RelativePoseError f(edge.T_from_to, sqrtInformation(edge.information));
  Eigen::Matrix<double, 6, 1> r;
  const Eigen::Vector3d ta = a.translation(), tb = b.translation();
  f(qa.coeffs().data(), ta.data(), qb.coeffs().data(), tb.data(), r.data());
  return r.norm();
}

PoseGraphSummary optimize(PoseGraph& graph, const PoseGraphConfig& config) {
  PoseGraphSummary summary;
  const int n = static_cast<int>(graph.nodes.size());
  auto missing = [n](int from, int to) {
    return from < 0 || to < 0 || from >= n || to >= n || from == to;
  };
  for (const auto& e : graph.edges)
    if (missing(e.from, e.to)) throw std::invalid_argument("pose graph: edge names a missing node");
  InertialStates& in = graph.inertial;
  const bool inertial = !in.edges.empty();
  if (inertial) {
    for (const auto& e : in.edges)
      if (missing(e.from, e.to) || e.pre.dt_s <= 0)
        throw std::invalid_argument("pose graph: bad inertial edge");
    if (static_cast<int>(in.velocities.size()) != n || static_cast<int>(in.biases.size()) != n)
      throw std::invalid_argument("pose graph: inertial states not sized like the nodes");
  }
  if (n < 2 || (graph.edges.empty() && !inertial)) return summary;

  Parameters p;
  p.q.resize(n);
  p.t.resize(n);
  p.v.assign(n, Eigen::Vector3d::Zero());
  p.b.assign(n, Eigen::Matrix<double, 6, 1>::Zero());
  for (int i = 0; i < n; ++i) {
    p.q[i] = Eigen::Quaterniond(graph.nodes[i].rotation()).normalized();
    p.t[i] = graph.nodes[i].translation();
    if (inertial) {
      p.v[i] = in.velocities[i];
      p.b[i] << in.biases[i].gyro_rad_s, in.biases[i].accel_m_s2;
    }
  }
  if (inertial) p.u = in.gravity_dir.normalized();

  // Stage 0: inertial initialisation on the fixed poses. Stage 1 without the robust losses when
  // warm-starting, stage 2 (or the only one) with them.
  const bool any_robust =
      std::any_of(graph.edges.begin(), graph.edges.end(), [](const auto& e) { return e.robust; });
  ceres::Solver::Summary s;
  bool first = true;
  for (const int stage : {0, 1, 2}) {
    if (stage == 0 && !(inertial && config.inertial_initialisation)) continue;
    if (stage == 1 && !(config.robust_warm_start && any_robust)) continue;
    const ceres::Solver::Summary st = solve(graph, p, config, stage == 2, stage == 0);
    if (first) summary.initial_cost = st.initial_cost;
    first = false;
    s = st;
    summary.iterations += static_cast<int>(s.iterations.size());
    if (!s.IsSolutionUsable()) break;
  }

  summary.final_cost = s.final_cost;
  summary.converged = s.IsSolutionUsable();
  if (!summary.converged) return summary;
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = p.q[i].normalized().toRotationMatrix();
    T.translation() = p.t[i];
    graph.nodes[i] = T;
    if (inertial) {
      in.velocities[i] = p.v[i];
      in.biases[i].gyro_rad_s = p.b[i].head<3>();
      in.biases[i].accel_m_s2 = p.b[i].tail<3>();
    }
  }
  if (inertial) in.gravity_dir = p.u.normalized();
  return summary;
}

}  // namespace unilips::mapping
