#include "unilips/mapping/pose_graph.hpp"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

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

// Builds and solves the problem on the parameter blocks q, t (node 0 held constant).
ceres::Solver::Summary solve(const std::vector<PoseGraphEdge>& edges,
                             std::vector<Eigen::Quaterniond>& q, std::vector<Eigen::Vector3d>& t,
                             const PoseGraphConfig& config, bool with_loss) {
  ceres::Problem problem;
  for (const auto& e : edges) {
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseError, 6, 4, 3, 4, 3>(
        new RelativePoseError(e.T_from_to, sqrtInformation(e.information)));
    ceres::LossFunction* loss =
        with_loss && e.robust ? new ceres::CauchyLoss(config.loop_loss_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, q[e.from].coeffs().data(), t[e.from].data(),
                             q[e.to].coeffs().data(), t[e.to].data());
  }
  for (std::size_t i = 0; i < q.size(); ++i)
    if (problem.HasParameterBlock(q[i].coeffs().data()))  // skip isolated nodes
      problem.SetManifold(q[i].coeffs().data(), new ceres::EigenQuaternionManifold);
  if (problem.HasParameterBlock(q[0].coeffs().data())) {
    problem.SetParameterBlockConstant(q[0].coeffs().data());
    problem.SetParameterBlockConstant(t[0].data());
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
  for (const auto& e : graph.edges)
    if (e.from < 0 || e.to < 0 || e.from >= n || e.to >= n || e.from == e.to)
      throw std::invalid_argument("pose graph: edge names a missing node");
  if (n < 2 || graph.edges.empty()) return summary;

  // Parameter storage: quaternion (x y z w, Eigen's memory order) and translation per node.
  std::vector<Eigen::Quaterniond> q(n);
  std::vector<Eigen::Vector3d> t(n);
  for (int i = 0; i < n; ++i) {
    q[i] = Eigen::Quaterniond(graph.nodes[i].rotation()).normalized();
    t[i] = graph.nodes[i].translation();
  }

  // Stage 1 without the robust losses when warm-starting, stage 2 (or the only one) with them.
  const bool any_robust =
      std::any_of(graph.edges.begin(), graph.edges.end(), [](const auto& e) { return e.robust; });
  ceres::Solver::Summary s;
  bool first = true;
  for (const bool with_loss : {false, true}) {
    if (!with_loss && !(config.robust_warm_start && any_robust)) continue;
    const ceres::Solver::Summary stage = solve(graph.edges, q, t, config, with_loss);
    if (first) summary.initial_cost = stage.initial_cost;
    first = false;
    s = stage;
    summary.iterations += static_cast<int>(s.iterations.size());
    if (!s.IsSolutionUsable()) break;
  }

  summary.final_cost = s.final_cost;
  summary.converged = s.IsSolutionUsable();
  if (!summary.converged) return summary;
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q[i].normalized().toRotationMatrix();
    T.translation() = t[i];
    graph.nodes[i] = T;
  }
  return summary;
}

}  // namespace unilips::mapping
