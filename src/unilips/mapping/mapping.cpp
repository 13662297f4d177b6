#include "unilips/mapping/mapping.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "unilips/core/se3.hpp"

namespace unilips::mapping {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Sequential scan-to-map refinement: keyframe k starts from keyframe k-1's refined pose times
// the odometry increment and is registered to the submap of its refine_neighbours predecessors.
void refineKeyframes(std::vector<Keyframe>& kfs, const MappingConfig& config) {
  RegistrationConfig reg = config.registration;
  reg.max_correspondence_m = config.refine_max_correspondence_m;
  std::vector<Eigen::Isometry3d> odo(kfs.size());
  for (std::size_t k = 0; k < kfs.size(); ++k) odo[k] = kfs[k].T_world;
  for (int k = 1; k < static_cast<int>(kfs.size()); ++k) {
    const Eigen::Isometry3d initial = kfs[k - 1].T_world * (odo[k - 1].inverse() * odo[k]);
    const core::VoxelHashMap submap =
        buildSubmap(kfs, k - config.refine_neighbours, k - 1, Eigen::Isometry3d::Identity(), reg);
    const Alignment a = alignToSubmap(kfs[k], submap, initial, reg);
    kfs[k].T_world = a.correspondences >= 6 ? a.T_map_source : initial;
  }
}

// The inertial part of the graph: preintegration between consecutive keyframes and the initial
// velocities (finite differences of the IMU positions), biases (zero) and gravity direction.
void addInertial(const std::vector<Keyframe>& kfs, const InertialPrior& prior, PoseGraph& g) {
  const std::vector<core::ImuSample>& imu = *prior.imu;
  const int n = static_cast<int>(kfs.size());
  if (imu.empty() || static_cast<std::size_t>(kfs.back().frame) >= prior.frame_times->size())
    return;
  InertialStates& in = g.inertial;
  in.T_lidar_imu = prior.T_lidar_imu;
  in.noise = prior.noise;
  in.floor = prior.floor;
  in.estimate_gravity = prior.estimate_gravity;
  in.bias_prior_gyro_rad_s = prior.bias_prior_gyro_rad_s;
  in.bias_prior_accel_m_s2 = prior.bias_prior_accel_m_s2;
  std::vector<double> t(n);
  std::vector<Eigen::Vector3d> p(n);
  for (int k = 0; k < n; ++k) {
    t[k] = (*prior.frame_times)[kfs[k].frame];
    p[k] = kfs[k].T_world * prior.T_lidar_imu.translation();
  }
  for (int k = 1; k < n; ++k) {
    InertialEdge e{k - 1, k, {}};
    if (preintegrate(imu, t[k - 1], t[k], ImuBias{}, prior.noise, e.pre)) in.edges.push_back(e);
  }
  if (in.edges.empty()) return;
  in.biases.assign(n, ImuBias{});
  in.velocities.assign(n, Eigen::Vector3d::Zero());
  for (int k = 0; k < n; ++k) {
    const int a = std::max(k - 1, 0), b = std::min(k + 1, n - 1);
    if (t[b] > t[a]) in.velocities[k] = (p[b] - p[a]) / (t[b] - t[a]);
  }
  // Gravity: minus the mean specific force over the first window, in the world.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int count = 0;
  for (const auto& s : imu)
    if (s.t >= t[0] && s.t <= t[0] + prior.gravity_init_window_s) f += s.accel_m_s2, ++count;
  if (count == 0) {
    for (const auto& s : imu) f += s.accel_m_s2;
    count = static_cast<int>(imu.size());
  }
  const Eigen::Matrix3d R_world_imu = kfs[0].T_world.rotation() * prior.T_lidar_imu.rotation();
  const Eigen::Vector3d f_world = R_world_imu * (f / count);
  if (f_world.norm() > 1e-6) in.gravity_dir = -f_world.normalized();
}

PoseGraph buildGraph(const std::vector<Keyframe>& kfs, const std::vector<LoopEdge>& loops,
                     const MappingConfig& config, const InertialPrior& inertial) {
  PoseGraph g;
  for (const auto& kf : kfs) g.nodes.push_back(kf.T_world);
  const Matrix6d odo_info =
      isotropicInformation(config.odometry_sigma_m, config.odometry_sigma_rad);
  const Matrix6d loop_info = isotropicInformation(config.loop_sigma_m, config.loop_sigma_rad);
  if (inertial.imu && inertial.frame_times) addInertial(kfs, inertial, g);
  const int n = static_cast<int>(kfs.size());
  const int max_span = g.inertial.edges.empty() ? 1 : std::max(1, config.odometry_span_keyframes);
  for (int span = 1; span <= max_span; ++span)
    for (int k = span; k < n; ++k)
      g.edges.push_back(
          {k - span, k, kfs[k - span].T_world.inverse() * kfs[k].T_world, odo_info, false});
  for (const auto& l : loops)
    g.edges.push_back({l.candidate, l.query, l.T_candidate_query, loop_info, true});
  return g;
}

}  // namespace

std::vector<int> selectKeyframes(const std::vector<Eigen::Isometry3d>& poses,
                                 const MappingConfig& config) {
  std::vector<int> kf;
  const int n = static_cast<int>(poses.size());
  for (int i = 0; i < n; ++i) {
    const bool take =
        kf.empty() || i == n - 1 || i - kf.back() >= config.keyframe_every_frames ||
        (poses[i].translation() - poses[kf.back()].translation()).norm() >= config.keyframe_every_m;
    if (take) kf.push_back(i);
  }
  return kf;
}

MappingResult refine(const core::ScanSource& scans, const core::ScanFlags& moving,
                     const std::vector<Eigen::Isometry3d>& T_world_scan_odometry,
                     const MappingConfig& config, const InertialPrior& inertial) {
  const auto t_total = Clock::now();
  if (moving.size() != scans.size() || T_world_scan_odometry.size() != scans.size())
    throw std::invalid_argument("mapping::refine: scans, moving flags and poses differ in size");
  MappingResult result;
  result.T_world_scan = T_world_scan_odometry;
  if (scans.size() < 2) return result;

  auto t0 = Clock::now();
  result.keyframes = selectKeyframes(T_world_scan_odometry, config);
  std::vector<Keyframe> kfs(result.keyframes.size());
  tbb::parallel_for(std::size_t{0}, kfs.size(), [&](std::size_t k) {  // independent keyframes
    const int i = result.keyframes[k];
    const auto scan = scans.scan(i);
    if (moving.count(i) != 0 && moving.count(i) != scan->size())
      throw std::invalid_argument("mapping::refine: moving flags differ in size from their scan");
    kfs[k] = makeKeyframe(i, *scan, moving[i], T_world_scan_odometry[i], config.registration);
  });
  result.timings.keyframes_s = since(t0);

  t0 = Clock::now();
  if (config.scan_to_map) refineKeyframes(kfs, config);
  result.timings.refine_s = since(t0);

  t0 = Clock::now();
  LoopClosureConfig loop = config.loop;
  loop.registration = config.registration;
  result.loops = detectLoops(kfs, loop);
  result.timings.loops_s = since(t0);

  t0 = Clock::now();
  PoseGraph graph = buildGraph(kfs, result.loops, config, inertial);
  result.inertial_edges = static_cast<int>(graph.inertial.edges.size());
  result.graph = optimize(graph, config.graph);
  result.inertial = graph.inertial;
  result.timings.graph_s = since(t0);

  // Corrections C_k = T'_k inv(T_k) of the keyframes, interpolated for the scans between them.
  std::vector<Eigen::Isometry3d> C(kfs.size());
  for (std::size_t k = 0; k < kfs.size(); ++k)
    C[k] = graph.nodes[k] * T_world_scan_odometry[result.keyframes[k]].inverse();
  for (std::size_t k = 0; k + 1 < kfs.size(); ++k) {
    const int a = result.keyframes[k], b = result.keyframes[k + 1];
    for (int i = a; i < b; ++i) {
      const double s = static_cast<double>(i - a) / (b - a);
      result.T_world_scan[i] = core::interpolate(C[k], C[k + 1], s) * T_world_scan_odometry[i];
    }
  }
  result.T_world_scan.back() = graph.nodes.back();
  result.timings.total_s = since(t_total);
  return result;
}

}  // namespace unilips::mapping
