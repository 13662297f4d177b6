#include "unilips/io/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "unilips/io/error.hpp"
#include "unilips/io/kitti_odometry.hpp"
#include "unilips/io/kitti_raw.hpp"

namespace unilips::io {

void checkIndex(std::size_t i, std::size_t n, const char* what) {
  if (i >= n) {
    throw std::out_of_range(std::string(what) + " index " + std::to_string(i) + " out of range (" +
                            std::to_string(n) + ")");
  }
}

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
  // Float math: atan2f's ~1e-7 rad error is ~2e-9 s of a 0.1 s sweep, and it is 2x faster.
  constexpr float kPi = std::numbers::pi_v<float>;
  const float d = static_cast<float>(std::max(0.0, duration_s));
  const float scale = d / (2.0f * kPi);
  cloud.time_s.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    cloud.time_s[i] = std::clamp((kPi - std::atan2(p.y(), p.x())) * scale, 0.0f, d);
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
