#include "unilips/io/kitti_bin.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"

namespace unilips::io {
namespace fs = std::filesystem;
static_assert(std::endian::native == std::endian::little, "KITTI files are little-endian");

namespace {

constexpr std::size_t kBytesPerPoint = 4 * sizeof(float);

std::size_t checkedCount(const fs::path& path, std::size_t bytes) {
  if (bytes % kBytesPerPoint != 0) {
    throw InputError(path, "truncated: " + std::to_string(bytes) + " bytes is not a multiple of " +
                               std::to_string(kBytesPerPoint));
  }
  if (bytes == 0) throw InputError(path, "empty scan: 0 points");
  return bytes / kBytesPerPoint;
}

}  // namespace

std::size_t kittiBinPointCount(const fs::path& path) {
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot open: " + ec.message());
  return checkedCount(path, static_cast<std::size_t>(bytes));
}

core::PointCloud readKittiBin(const fs::path& path) {
  const std::string bytes = readFileBytes(path);
  const std::size_t n = checkedCount(path, bytes.size());
  core::PointCloud cloud;
  cloud.xyz.resize(n);
  cloud.intensity.resize(n);
  const char* src = bytes.data();
  for (std::size_t i = 0; i < n; ++i, src += kBytesPerPoint) {
    float v[4];
    std::memcpy(v, src, kBytesPerPoint);
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
        !std::isfinite(v[3])) {
      throw InputError(path, "non-finite point at index " + std::to_string(i));
    }
    cloud.xyz[i] = Eigen::Vector3f(v[0], v[1], v[2]);
    cloud.intensity[i] = v[3];
  }
  return cloud;
}

void writeKittiBin(const fs::path& path, const core::PointCloud& cloud) {
  writeKittiBin(path, cloud.xyz, cloud.intensity);
}

void writeKittiBin(const fs::path& path, std::span<const Eigen::Vector3f> xyz,
                   std::span<const float> intensity) {
  const bool has_intensity = intensity.size() == xyz.size();
  if (!intensity.empty() && !has_intensity) {
    throw std::invalid_argument(path.string() + ": intensity size does not match xyz size");
  }
  constexpr std::size_t kChunk = 4096;  // points per write (64 KB)
  std::vector<float> out(4 * std::min(kChunk, xyz.size()));
  AtomicFileWriter file(path);
  for (std::size_t first = 0; first < xyz.size(); first += kChunk) {
    const std::size_t n = std::min(kChunk, xyz.size() - first);
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3f& p = xyz[first + k];
      out[4 * k + 0] = p.x();
      out[4 * k + 1] = p.y();
      out[4 * k + 2] = p.z();
      out[4 * k + 3] = has_intensity ? intensity[first + k] : 0.0f;
    }
    file.write(out.data(), 4 * n * sizeof(float));
  }
  file.commit();
}

}  // namespace unilips::io
