#pragma once
// KITTI Velodyne scans: float32 little-endian records (x, y, z in metres, reflectance 0..1),
// 16 bytes per point, no header. The format carries no per-point time (time_s stays empty).
#include <Eigen/Core>
#include <filesystem>
#include <span>

#include "unilips/core/point_cloud.hpp"

namespace unilips::io {

// Throws InputError on a missing file, a size that is not a multiple of 16 bytes, an empty scan
// and non-finite values ("non-finite point at index i").
core::PointCloud readKittiBin(const std::filesystem::path& path);

// Number of points a .bin file holds, from its size alone (no read); throws like readKittiBin.
std::size_t kittiBinPointCount(const std::filesystem::path& path);

// Writes x, y, z, intensity (0 when the cloud has no intensities); atomic.
void writeKittiBin(const std::filesystem::path& path, const core::PointCloud& cloud);
// The same from the points and their intensities (one per point, or none: then 0), written a
// chunk at a time without a copy of the whole scan (a dense frame is about 17 MB). Throws
// std::invalid_argument on a size mismatch.
void writeKittiBin(const std::filesystem::path& path, std::span<const Eigen::Vector3f> xyz,
                   std::span<const float> intensity);

}  // namespace unilips::io
