#include "unilips/io/sequence.hpp"

#include <algorithm>
#include <cmath>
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
