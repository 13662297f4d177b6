// f_map on a simulated closed urban loop: the ego drives around one block back to its start.
// The IMU-aided f_pose closes this loop within a few cm, so one test injects a controlled yaw
// drift (0.05 deg per frame) into its poses, another runs a degraded f_pose that drifts by
// itself; the mapping must find the loop and remove the drift. Movers are excluded with the exact
// ground-truth labels (an oracle f_mos).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "unilips/core/labels.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/eval/odometry.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/mapping/mapping.hpp"
#include "unilips/mapping/static_map.hpp"
#include "unilips/odometry/odometry.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

struct Drive {
  std::vector<std::vector<Eigen::Vector3f>> scans;  // deskewed by f_pose
  std::vector<std::vector<uint8_t>> moving;         // ground truth
  std::vector<Eigen::Isometry3d> odometry, truth;   // T_lidar0_lidar
  // f_pose degraded (1.5 m voxels, 40 m range): drifts naturally; and its deskewed scans.
  std::vector<Eigen::Isometry3d> odometry_degraded;
  std::vector<std::vector<Eigen::Vector3f>> scans_degraded;
  std::vector<core::ImuSample> imu;  // the drive's 100 Hz IMU
  Eigen::Isometry3d T_lidar_imu = Eigen::Isometry3d::Identity();
  std::vector<double> frame_times;  // log clock
  double odometry_s = 0;
};

// 150 frames at 12 m/s around a 45 m block (the loop closes after ~140 frames), simulated and
// run through f_pose once for the binary.
const Drive& loopDrive() {
  static const Drive drive = [] {
    const fs::path dir = fs::temp_directory_path() / ("unilips_map_" + std::to_string(::getpid()));
    sim::SimConfig c;
    c.frames = 150;
    c.camera = false;
    c.world.loop = true;
    c.world.block_m = 45;
    c.world.ego_speed_m_s = 12;
    c.world.ego_max_lateral_accel_m_s2 = 0;  // constant speed through the turns: a short loop
    c.world.traffic_density = 0.3;
    c.overwrite = true;
    sim::simulate(c, dir);
    const auto seq = io::openSequence(dir);
    Drive d;
    d.truth = io::readKittiPoses(dir / "gt/poses.txt");
    d.imu = seq->imu();
    d.T_lidar_imu = seq->T_lidar_imu();
    for (std::size_t i = 0; i < seq->numFrames(); ++i) d.frame_times.push_back(seq->frameTime(i));
    odometry::Odometry odo;
    odo.setImu(seq->imu(), seq->T_lidar_imu());  // without the gyro f_pose loses the 12 m/s turns
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < seq->numFrames(); ++i) {
      const core::PointCloud cloud = seq->scan(i);
      const auto sweep = seq->sweepTimes(i).value();
      odometry::FrameInput in{&cloud, sweep.first, sweep.second - sweep.first,
                              seq->frameTime(i) - sweep.first};
      auto r = odo.registerFrame(in);
      d.odometry.push_back(r.T_world_lidar);
      d.scans.push_back(std::move(r.deskewed));
      std::vector<uint8_t> flags;
      const std::vector<uint32_t> labels = seq->labels(i).value();
      for (uint32_t w : labels) flags.push_back(core::isMoving(core::semanticOf(w)) ? 1 : 0);
      d.moving.push_back(std::move(flags));
    }
    d.odometry_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Eigen::Isometry3d T0inv = d.odometry.front().inverse();
    for (auto& p : d.odometry) p = T0inv * p;
    odometry::OdometryConfig degraded;
    degraded.voxel_m = 1.5;
    degraded.max_range_m = 40;
    odometry::Odometry coarse(degraded);
    coarse.setImu(seq->imu(), seq->T_lidar_imu());
    for (std::size_t i = 0; i < seq->numFrames(); ++i) {
      const core::PointCloud cloud = seq->scan(i);
      const auto sweep = seq->sweepTimes(i).value();
      odometry::FrameInput in{&cloud, sweep.first, sweep.second - sweep.first,
                              seq->frameTime(i) - sweep.first};
      auto r = coarse.registerFrame(in);
      d.odometry_degraded.push_back(r.T_world_lidar);
      d.scans_degraded.push_back(std::move(r.deskewed));
    }
    const Eigen::Isometry3d T0inv_degraded = d.odometry_degraded.front().inverse();
    for (auto& p : d.odometry_degraded) p = T0inv_degraded * p;
    fs::remove_all(dir);
    return d;
  }();
  return drive;
}

double endPointError(const std::vector<Eigen::Isometry3d>& est,
                     const std::vector<Eigen::Isometry3d>& gt) {
  return (est.back().translation() - gt.back().translation()).norm();
}

double ate(const std::vector<Eigen::Isometry3d>& est, const std::vector<Eigen::Isometry3d>& gt) {
  eval::OdometryEvalConfig cfg;
  cfg.lengths_m = {50, 100};
  return eval::evaluateOdometry(est, gt, cfg).ate_m;
}

// f_pose with an extra yaw of yaw_rad per frame (a gyro-bias-like drift).
std::vector<Eigen::Isometry3d> withYawDrift(const std::vector<Eigen::Isometry3d>& poses,
                                            double yaw_rad) {
  std::vector<Eigen::Isometry3d> out = {poses.front()};
  const Eigen::Isometry3d bias = core::fromRollPitchYaw(0, 0, yaw_rad, Eigen::Vector3d::Zero());
  for (std::size_t i = 1; i < poses.size(); ++i)
    out.push_back(out.back() * (poses[i - 1].inverse() * poses[i]) * bias);
  return out;
}

void report(const char* name, const std::vector<Eigen::Isometry3d>& odo,
            const mapping::MappingResult& r, const Drive& d) {
  const auto& t = r.timings;
  std::printf(
      "%s: end point %.3f -> %.3f m, ATE %.3f -> %.3f m, %zu keyframes, %zu loops, "
      "time %.2f s (%.1f ms/frame: keyframes %.2f refine %.2f loops %.2f graph %.3f s)\n",
      name, endPointError(odo, d.truth), endPointError(r.T_world_scan, d.truth), ate(odo, d.truth),
      ate(r.T_world_scan, d.truth), r.keyframes.size(), r.loops.size(), t.total_s,
      1e3 * t.total_s / d.scans.size(), t.keyframes_s, t.refine_s, t.loops_s, t.graph_s);
  for (const auto& l : r.loops) {
    const Eigen::Isometry3d truth = d.truth[l.candidate_frame].inverse() * d.truth[l.query_frame];
    const Eigen::Isometry3d err = truth.inverse() * l.T_candidate_query;
    std::printf(
        "  loop %d -> %d (scans %d -> %d): fitness %.2f rmse %.3f m, edge error %.3f m %.3f deg\n",
        l.candidate, l.query, l.candidate_frame, l.query_frame, l.fitness, l.rmse_m,
        err.translation().norm(), Eigen::AngleAxisd(err.rotation()).angle() * 180 / M_PI);
  }
}

void expectLoopsCorrect(const mapping::MappingResult& r, const Drive& d) {
  ASSERT_FALSE(r.loops.empty());
  for (const auto& l : r.loops) {
    EXPECT_GT(l.query_frame - l.candidate_frame, 100);
    const Eigen::Isometry3d truth = d.truth[l.candidate_frame].inverse() * d.truth[l.query_frame];
    const Eigen::Isometry3d err = truth.inverse() * l.T_candidate_query;
    EXPECT_LT(err.translation().norm(), 0.15);
    EXPECT_LT(Eigen::AngleAxisd(err.rotation()).angle(), 0.5 * M_PI / 180);
  }
}

}  // namespace

TEST(MappingSim, ClosedLoopWithOdometryAsIs) {
  const Drive& d = loopDrive();
  std::printf("f_pose: %.1f ms/frame over %zu frames, path %.1f m\n",
              1e3 * d.odometry_s / d.scans.size(), d.scans.size(),
              eval::evaluateOdometry(d.odometry, d.truth).path_length_m);
  const auto r = mapping::refine(core::BorrowedScans(d.scans), d.moving, d.odometry);
  report("f_map on f_pose", d.odometry, r, d);
  ASSERT_EQ(r.T_world_scan.size(), d.scans.size());
  expectLoopsCorrect(r, d);
  // The IMU-aided f_pose already closes this loop within ~5 cm, about the accuracy of a loop
  // edge: the mapping must find the loop and do no harm here (the drift test below shows gains).
  EXPECT_LT(endPointError(r.T_world_scan, d.truth), endPointError(d.odometry, d.truth) + 0.05);
  EXPECT_LT(ate(r.T_world_scan, d.truth), ate(d.odometry, d.truth) + 0.02);
}

TEST(MappingSim, ClosedLoopWithInjectedYawDrift) {
  const Drive& d = loopDrive();
  // 0.05 deg per frame: ~7 deg of heading error when the loop closes.
  const auto drifted = withYawDrift(d.odometry, 0.05 * M_PI / 180);
  for (const bool scan_to_map : {false, true}) {
    mapping::MappingConfig cfg;
    cfg.scan_to_map = scan_to_map;
    const auto r = mapping::refine(core::BorrowedScans(d.scans), d.moving, drifted, cfg);
    report(scan_to_map ? "f_map (scan-to-map + graph) on drifted f_pose"
                       : "f_map (graph only) on drifted f_pose",
           drifted, r, d);
    expectLoopsCorrect(r, d);
    EXPECT_LT(endPointError(r.T_world_scan, d.truth), 0.2 * endPointError(drifted, d.truth));
    EXPECT_LT(ate(r.T_world_scan, d.truth), 0.5 * ate(drifted, d.truth));
  }
}

TEST(MappingSim, StaticMapOfTheKeyframes) {
  const Drive& d = loopDrive();
  std::vector<std::vector<Eigen::Vector3f>> scans;
  std::vector<std::vector<uint8_t>> moving;
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t i = 0; i < d.scans.size(); i += 10) {
    scans.push_back(d.scans[i]);
    moving.push_back(d.moving[i]);
    poses.push_back(d.truth[i]);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto map = mapping::buildStaticMap(core::BorrowedScans(scans), moving, poses, 0.1);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t in, multi = 0;
  in = 0;
  for (const auto& s : scans) in += s.size();
  for (const uint32_t o : map.observations) multi += o > 1;
  std::printf(
      "static map: %zu scans, %zu points -> %zu map points (%.0f %% seen by > 1 scan), %.2f s\n",
      scans.size(), in, map.points.size(), 100.0 * multi / map.points.size(), s);
  EXPECT_GT(map.points.size(), 10000u);
  EXPECT_LT(map.points.size(), in);
  for (const uint32_t o : map.observations) ASSERT_GE(o, 1u);
}

// The inertial prior alone (no loop closure): f_pose loses 1.5 deg of heading at one frame (as
// in a badly registered turn); the IMU preintegration residuals, their biases estimated on the
// rest of the drive, take part of the jump out. Measured: end point 1.40 -> 0.96 m, ATE 0.45 ->
// 0.30 m. Only part: the odometry edges spanning up to 8 keyframes (MappingConfig::
// odometry_span_keyframes) that straddle the jump all assert it.
TEST(MappingSim, ImuPriorRemovesAHeadingJumpWithoutLoops) {
  const Drive& d = loopDrive();
  std::vector<Eigen::Isometry3d> jumped = d.odometry;
  const Eigen::Isometry3d jump = core::fromRollPitchYaw(0, 0, 1.5 * M_PI / 180, {0, 0, 0});
  jumped[60] = jumped[60] * jump;
  for (std::size_t i = 61; i < jumped.size(); ++i)
    jumped[i] = jumped[i - 1] * (d.odometry[i - 1].inverse() * d.odometry[i]);
  mapping::MappingConfig cfg;
  cfg.loop.loop_radius_m = 0;  // no loop candidates
  mapping::InertialPrior inertial{&d.imu, d.T_lidar_imu, &d.frame_times};
  const auto r = mapping::refine(core::BorrowedScans(d.scans), d.moving, jumped, cfg, inertial);
  const auto plain = mapping::refine(core::BorrowedScans(d.scans), d.moving, jumped, cfg);
  std::printf(
      "IMU residuals: %d; end point with the jump %.3f m, graph without IMU %.3f m, with "
      "%.3f m; ATE %.3f -> %.3f m\n",
      r.inertial_edges, endPointError(jumped, d.truth), endPointError(plain.T_world_scan, d.truth),
      endPointError(r.T_world_scan, d.truth), ate(jumped, d.truth), ate(r.T_world_scan, d.truth));
  EXPECT_TRUE(r.loops.empty());
  EXPECT_GT(r.inertial_edges, 40);
  EXPECT_LT(endPointError(r.T_world_scan, d.truth), 0.8 * endPointError(jumped, d.truth));
  EXPECT_LT(ate(r.T_world_scan, d.truth), 0.8 * ate(jumped, d.truth));
  EXPECT_NEAR(endPointError(plain.T_world_scan, d.truth), endPointError(jumped, d.truth), 0.05);
}

// Natural drift: f_pose in a degraded configuration (coarse voxels, short range) drifts on its
// own around the loop; the loop closure and the graph must take most of it out.
TEST(MappingSim, LoopClosureReducesNaturalDriftOfDegradedOdometry) {
  const Drive& d = loopDrive();
  const auto r =
      mapping::refine(core::BorrowedScans(d.scans_degraded), d.moving, d.odometry_degraded);
  report("f_map on degraded f_pose", d.odometry_degraded, r, d);
  ASSERT_FALSE(r.loops.empty());
  for (const auto& l : r.loops) {  // the degraded keyframes register a little less exactly
    const Eigen::Isometry3d truth = d.truth[l.candidate_frame].inverse() * d.truth[l.query_frame];
    const Eigen::Isometry3d err = truth.inverse() * l.T_candidate_query;
    EXPECT_LT(err.translation().norm(), 0.15);
    EXPECT_LT(Eigen::AngleAxisd(err.rotation()).angle(), 1.0 * M_PI / 180);
  }
  // Measured: end point 2.2 -> 0.04 m, ATE 0.92 -> 0.49 m.
  EXPECT_GT(endPointError(d.odometry_degraded, d.truth), 1.0);  // the drift is real
  EXPECT_LT(endPointError(r.T_world_scan, d.truth),
            0.1 * endPointError(d.odometry_degraded, d.truth));
  EXPECT_LT(ate(r.T_world_scan, d.truth), 0.7 * ate(d.odometry_degraded, d.truth));
}
