// f_map with the IMU preintegration prior against ground truth: the simulated 100-frame urban
// drive (`unilips demo`'s scene, exact poses) and the real KITTI raw 0013 (40 frames, the OXTS
// trajectory as reference). The refined poses must be at least as accurate as f_pose's.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "unilips/eval/odometry.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/mapping/mapping.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

struct Outcome {
  double odo_ate_m = 0, odo_end_m = 0, ref_ate_m = 0, ref_end_m = 0;
  mapping::MappingResult refined;
};

std::string fmtVec(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%.4f %.4f %.4f)", v.x(), v.y(), v.z());
  return buf;
}

double endPointError(const std::vector<Eigen::Isometry3d>& est,
                     const std::vector<Eigen::Isometry3d>& gt) {
  const Eigen::Isometry3d a = est.front().inverse() * est.back();
  const Eigen::Isometry3d b = gt.front().inverse() * gt.back();
  return (a.translation() - b.translation()).norm();
}

// f_pose (with the IMU) and f_mos, then f_map on their output (with the IMU prior or not).
Outcome runOn(const io::Sequence& seq, const std::vector<Eigen::Isometry3d>& truth,
              bool mapping_imu) {
  pipeline::LidarBranchConfig lb;
  const pipeline::LidarBranchResult lidar = pipeline::runLidarBranch(seq, lb, {}, true);
  std::vector<double> frame_times(seq.numFrames());
  for (std::size_t i = 0; i < frame_times.size(); ++i) frame_times[i] = seq.frameTime(i);
  mapping::InertialPrior inertial;
  if (mapping_imu) {
    inertial.imu = &seq.imu();
    inertial.T_lidar_imu = seq.T_lidar_imu();
    inertial.frame_times = &frame_times;
  }
  mapping::MappingConfig cfg;
  Outcome o;
  o.refined = mapping::refine(core::BorrowedScans(lidar.deskewed), lidar.moving, lidar.poses, cfg,
                              inertial);
  eval::OdometryEvalConfig ec;
  ec.lengths_m = {10};
  o.odo_ate_m = eval::evaluateOdometry(lidar.poses, truth, ec).ate_m;
  o.ref_ate_m = eval::evaluateOdometry(o.refined.T_world_scan, truth, ec).ate_m;
  o.odo_end_m = endPointError(lidar.poses, truth);
  o.ref_end_m = endPointError(o.refined.T_world_scan, truth);
  const auto& in = o.refined.inertial;
  std::printf(
      "f_pose ATE %.4f m, end point %.4f m; f_map ATE %.4f m, end point %.4f m (%d IMU "
      "residuals, %d iterations)\n",
      o.odo_ate_m, o.odo_end_m, o.ref_ate_m, o.ref_end_m, o.refined.inertial_edges,
      o.refined.graph.iterations);
  if (!in.biases.empty())
    std::printf("  gravity %.4f %.4f %.4f, bias gyro %s accel %s (first keyframe)\n",
                in.gravity_dir.x(), in.gravity_dir.y(), in.gravity_dir.z(),
                fmtVec(in.biases.front().gyro_rad_s).c_str(),
                fmtVec(in.biases.front().accel_m_s2).c_str());
  return o;
}

}  // namespace

TEST(MappingImu, SimulatedUrbanDriveAtLeastAsGoodAsOdometry) {
  const fs::path dir =
      fs::temp_directory_path() / ("unilips_map_imu_" + std::to_string(::getpid()));
  sim::SimConfig c;  // the default urban scene of `unilips demo`
  c.frames = 100;
  c.camera = false;
  c.overwrite = true;
  sim::simulate(c, dir);
  const auto seq = io::openSequence(dir);
  const auto truth = io::readKittiPoses(dir / "gt/poses.txt");
  const Outcome o = runOn(*seq, truth, true);
  fs::remove_all(dir);
  EXPECT_LE(o.ref_ate_m, o.odo_ate_m);
  EXPECT_LE(o.ref_end_m, o.odo_end_m);
}

TEST(MappingImu, KittiRawAtLeastAsGoodAsOdometry) {
  const fs::path drive =
      fs::path(UNILIPS_DATA_DIR) / "kitti_raw/2011_09_26/2011_09_26_drive_0013_sync";
  const auto seq = io::openSequence(drive);
  const Outcome o = runOn(*seq, *seq->referencePoses(), true);
  EXPECT_LE(o.ref_ate_m, o.odo_ate_m);
  EXPECT_LE(o.ref_end_m, o.odo_end_m);
}
