#pragma once
// KITTI pose files: one pose per line, the first three rows of the 4x4 matrix, row-major
// (12 numbers separated by spaces). Blank lines are ignored.
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

namespace unilips::io {

// Throws InputError on a missing file or a line without exactly 12 numbers (names the line).
std::vector<Eigen::Isometry3d> readKittiPoses(const std::filesystem::path& path);

// Writes "%.16e" numbers (17 significant digits), so values round-trip exactly; atomic.
void writeKittiPoses(const std::filesystem::path& path,
                     const std::vector<Eigen::Isometry3d>& poses);

}  // namespace unilips::io
