#pragma once
// Runs f_pose over a sequence (test helper): poses T_lidar0_lidar at the frame times.
#include <vector>

#include "unilips/io/sequence.hpp"
#include "unilips/odometry/odometry.hpp"

namespace unilips::odometry::testing {

inline std::vector<Eigen::Isometry3d> runOdometry(const io::Sequence& seq, Odometry& odo) {
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    const core::PointCloud cloud = seq.scan(i);
    FrameInput in{&cloud, 0, 0.1, 0.05};
    if (const auto sweep = seq.sweepTimes(i)) {
      in.t_start_s = sweep->first;
      in.period_s = sweep->second - sweep->first;
      in.t_ref_s = seq.frameTime(i) - sweep->first;
    } else {
      in.t_start_s = seq.frameTime(i) - 0.05;
    }
    poses.push_back(odo.registerFrame(in).T_world_lidar);
  }
  const Eigen::Isometry3d T0inv = poses.front().inverse();
  for (auto& p : poses) p = T0inv * p;
  return poses;
}

}  // namespace unilips::odometry::testing
