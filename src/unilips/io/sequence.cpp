#include "unilips/io/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "unilips/io/error.hpp"
#include "unilips/io/kitti_odometry.hpp"
#include "unilips/io/kitti_raw.hpp"

namespace unilips::io {
namespace fs = std::filesystem;

std::unique_ptr<Sequence> openSequence(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "no such folder");
  if (fs::is_directory(dir / "velodyne_points", ec)) {
    return std::make_unique<KittiRawSequence>(dir);
  }
  if (fs::is_directory(dir / "velodyne", ec)) return std::make_unique<KittiOdometrySequence>(dir);
  throw InputError(dir,
                   "not a KITTI raw drive (no velodyne_points/) nor a KITTI odometry sequence "
                   "(no velodyne/)");
}

void sweepPointTimes(core::PointCloud& cloud, double duration_s) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double d = std::max(0.0, duration_s);
  cloud.time_s.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    const double t = (std::numbers::pi - std::atan2(double(p.y()), double(p.x()))) / kTwoPi * d;
    cloud.time_s[i] = static_cast<float>(std::clamp(t, 0.0, d));
  }
}

std::vector<fs::path> sortedFiles(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > ext.size() && name.ends_with(ext)) {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace unilips::io
