#pragma once
// Hand-made logs and predictions for the scoring tests.
//
// The hand-made log is a KITTI odometry sequence (velodyne/, labels/, times.txt, calib.txt with
// Tr = identity, poses.txt) of kFrames frames of kPoints points; frame i sits at x = i m (yaw 0),
// its point k at (5 + k, 0.7 k, 0) m in the LiDAR frame, labelled by k:
//   k 0-7 road, 8-9 building, 10-11 moving-car, 12-13 car, 14-15 building, 16-17 vegetation,
//   18 unlabeled (0), 19 outlier (1; ignored like unlabeled).
// So per frame 8 road, 4 building, 4 car (2 of them moving), 2 vegetation, 2 ignored points.
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace unilips::scoring::test {

inline constexpr int kFrames = 32;
inline constexpr int kPoints = 20;

// A fresh, empty folder under the temp dir (removed first if it exists).
std::filesystem::path freshDir(const std::string& name);

std::string frameName(int i);  // "000005"
uint16_t handLabel(int k);     // the SemanticKITTI id of point k (above)
Eigen::Vector3f handPoint(int k);
Eigen::Isometry3d handPose(int i);  // T_lidar0_lidari: x = i m

// A 3-frame simulated drive (sim::simulate, default config: camera, ground-truth labels, boxes,
// depth), made once per test binary and removed at exit. Read-only: copy it to change it.
inline constexpr int kSimFrames = 3;
const std::filesystem::path& simulatedDrive();

// Writes the hand-made log into dir and returns dir.
std::filesystem::path writeHandLog(const std::filesystem::path& dir);

// Writes one label file per frame, labels(frame, k) giving the word of point k.
template <class Fn>
void writeLabelFolder(const std::filesystem::path& dir, Fn labels);
void writeLabelFile(const std::filesystem::path& file, const std::vector<uint32_t>& words);

template <class Fn>
void writeLabelFolder(const std::filesystem::path& dir, Fn labels) {
  for (int i = 0; i < kFrames; ++i) {
    std::vector<uint32_t> words(kPoints);
    for (int k = 0; k < kPoints; ++k) words[k] = labels(i, k);
    writeLabelFile(dir / (frameName(i) + ".label"), words);
  }
}

}  // namespace unilips::scoring::test
