#include "unilips/io/poses_file.hpp"

#include <cstdio>
#include <sstream>
#include <string>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/text.hpp"

namespace unilips::io {

std::vector<Eigen::Isometry3d> readKittiPoses(const std::filesystem::path& path) {
  std::istringstream in(readFileBytes(path));
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> v;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (isBlank(line)) continue;
    if (!parseNumbers(line, v) || v.size() != 12) {
      throw InputError(path, "line " + std::to_string(line_no) +
                                 ": expected 12 numbers (a row-major 3x4 pose), got \"" + line +
                                 "\"");
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) T.matrix()(r, c) = v[4 * r + c];
    }
    poses.push_back(T);
  }
  return poses;
}

void writeKittiPoses(const std::filesystem::path& path,
                     const std::vector<Eigen::Isometry3d>& poses) {
  std::string text;
  text.reserve(poses.size() * 12 * 24);
  char buf[32];
  for (const Eigen::Isometry3d& T : poses) {
    for (int k = 0; k < 12; ++k) {
      std::snprintf(buf, sizeof(buf), "%.16e", T.matrix()(k / 4, k % 4));
      if (k > 0) text += ' ';
      text += buf;
    }
    text += '\n';
  }
  writeTextAtomic(path, text);
}

}  // namespace unilips::io
