// runLidarBranch runs f_mos on its own thread beside the odometry: it must give what
// runOdometry followed by runMos gives, bit for bit, also around a scan that cannot be read,
// and pass on an error from either side without hanging.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

// A 16-frame urban drive whose scan 6 is cut to nothing (skipped by the odometry).
struct Drive {
  fs::path dir = fs::temp_directory_path() / ("unilips_lidar_branch_" + std::to_string(::getpid()));
  Drive() {
    sim::SimConfig c;
    c.frames = 16;
    c.camera = false;
    c.world.seed = 3;
    c.overwrite = true;
    sim::simulate(c, dir);
    std::ofstream(dir / "velodyne_points/data/0000000006.bin", std::ios::trunc);
  }
  ~Drive() { fs::remove_all(dir); }
};

const Drive& drive() {
  static const Drive d;
  return d;
}

bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return a.matrix() == b.matrix();
}

}  // namespace

TEST(LidarBranch, SideBySideEqualsOneAfterTheOther) {
  const auto seq = io::openSequence(drive().dir);
  const std::size_t n = seq->numFrames();
  ASSERT_EQ(n, 16u);
  pipeline::LidarBranchConfig config;
  config.mos.window = 3;
  const auto poses = pipeline::runOdometry(*seq, config);
  const auto moving = pipeline::runMos(*seq, poses, config.mos);

  std::map<std::string, int> last_done;
  std::vector<std::size_t> sunk;
  const auto r = pipeline::runLidarBranch(
      *seq, config,
      [&](const std::string& stage, int done, int total) {
        EXPECT_EQ(total, static_cast<int>(n));
        EXPECT_EQ(done, last_done[stage] + 1) << stage;  // in order, one at a time
        last_done[stage] = done;
      },
      true, [&](std::size_t i, const std::vector<Eigen::Vector3f>&) { sunk.push_back(i); });
  EXPECT_EQ(last_done["odometry"], static_cast<int>(n));
  EXPECT_EQ(last_done["mos"], static_cast<int>(n));
  ASSERT_EQ(r.poses.size(), n);
  ASSERT_EQ(r.moving.size(), n);
  ASSERT_EQ(r.deskewed.size(), n);
  std::size_t movers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(sunk[i], i);
    EXPECT_TRUE(samePose(r.poses[i], poses[i])) << i;
    EXPECT_EQ(r.moving[i], moving[i]) << i;
    EXPECT_EQ(r.deskewed[i], pipeline::deskewedScan(*seq, i, poses).xyz) << i;
    for (const uint8_t m : r.moving[i]) movers += m;
  }
  EXPECT_TRUE(r.deskewed[6].empty());  // the cut scan: no points, no flags
  EXPECT_TRUE(r.moving[6].empty());
  EXPECT_FALSE(r.deskewed[5].empty());
  EXPECT_GT(movers, 0u);  // the comparison covers moving flags, not only zeros
  EXPECT_GE(r.odometry_s, 0.0);
  EXPECT_GE(r.mos_s, 0.0);
}

// A sink that fails (a full disk) stops the branch with its own error.
TEST(LidarBranch, AnErrorOfTheMosThreadIsRethrown) {
  const auto seq = io::openSequence(drive().dir);
  pipeline::LidarBranchConfig config;
  config.mos.window = 1;
  EXPECT_THROW(
      {
        try {
          pipeline::runLidarBranch(*seq, config, {}, false,
                                   [](std::size_t i, const std::vector<Eigen::Vector3f>&) {
                                     if (i == 2) throw std::runtime_error("sink full");
                                   });
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "sink full");
          throw;
        }
      },
      std::runtime_error);
}

// A progress callback that fails in the odometry's reports: that error, not an echo of it.
TEST(LidarBranch, AnErrorOfTheOdometryIsRethrown) {
  const auto seq = io::openSequence(drive().dir);
  EXPECT_THROW(
      {
        try {
          pipeline::runLidarBranch(*seq, {}, [](const std::string& stage, int done, int) {
            if (stage == "odometry" && done == 9) throw std::logic_error("stop");
          });
        } catch (const std::logic_error& e) {
          EXPECT_STREQ(e.what(), "stop");
          throw;
        }
      },
      std::logic_error);
}
