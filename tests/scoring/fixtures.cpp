#include "fixtures.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>

#include "unilips/core/labels.hpp"
#include "unilips/core/point_cloud.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/sim/simulator.hpp"

namespace unilips::scoring::test {
namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("unilips_scoring_{}_{}", name, ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string frameName(int i) {
  return fmt::format("{:06d}", i);
}

uint16_t handLabel(int k) {
  using namespace core::label;
  if (k < 8) return kRoad;
  if (k < 10) return kBuilding;
  if (k < 12) return kMovingCar;
  if (k < 14) return kCar;
  if (k < 16) return kBuilding;
  if (k < 18) return kVegetation;
  return k == 18 ? kUnlabeled : kOutlier;
}

Eigen::Vector3f handPoint(int k) {
  return {5.0f + static_cast<float>(k), 0.7f * static_cast<float>(k), 0.0f};
}

Eigen::Isometry3d handPose(int i) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = i;
  return T;
}

const fs::path& simulatedDrive() {
  struct Drive {
    fs::path dir = freshDir("sim") / "drive";
    Drive() {
      sim::SimConfig c;
      c.frames = kSimFrames;
      sim::simulate(c, dir);
    }
    ~Drive() { fs::remove_all(dir.parent_path()); }
  };
  static const Drive drive;
  return drive.dir;
}

void writeLabelFile(const fs::path& file, const std::vector<uint32_t>& words) {
  io::writeLabels(file, words);
}

fs::path writeHandLog(const fs::path& dir) {
  core::PointCloud cloud;
  for (int k = 0; k < kPoints; ++k) {
    cloud.xyz.push_back(handPoint(k));
    cloud.intensity.push_back(0.5f);
  }
  std::vector<Eigen::Isometry3d> poses;
  std::ofstream times(dir / "times.txt");
  for (int i = 0; i < kFrames; ++i) {
    io::writeKittiBin(dir / "velodyne" / (frameName(i) + ".bin"), cloud);
    times << fmt::format("{:.6e}\n", 0.1 * i);
    poses.push_back(handPose(i));
  }
  writeLabelFolder(dir / "labels", [](int, int k) { return uint32_t{handLabel(k)}; });
  // Tr = identity: camera-0 poses are the LiDAR poses.
  std::ofstream calib(dir / "calib.txt");
  const std::string P = "700 0 600 0 0 700 180 0 0 0 1 0";
  for (int c = 0; c < 4; ++c) calib << "P" << c << ": " << P << "\n";
  calib << "Tr: 1 0 0 0 0 1 0 0 0 0 1 0\n";
  io::writeKittiPoses(dir / "poses.txt", poses);
  return dir;
}

}  // namespace unilips::scoring::test
