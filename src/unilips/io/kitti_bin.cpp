#include "unilips/io/kitti_bin.hpp"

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
  const bool has_intensity = cloud.intensity.size() == cloud.size();
  if (!cloud.intensity.empty() && !has_intensity) {
    throw std::invalid_argument(path.string() + ": intensity size does not match xyz size");
  }
  std::vector<float> out(4 * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out[4 * i + 0] = cloud.xyz[i].x();
    out[4 * i + 1] = cloud.xyz[i].y();
    out[4 * i + 2] = cloud.xyz[i].z();
    out[4 * i + 3] = has_intensity ? cloud.intensity[i] : 0.0f;
  }
  writeFileAtomic(path, out.data(), out.size() * sizeof(float));
}

}  // namespace unilips::io
