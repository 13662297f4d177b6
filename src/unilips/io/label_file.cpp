#include "unilips/io/label_file.hpp"

#include <cstring>
#include <string>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"

namespace unilips::io {

std::vector<uint32_t> readLabels(const std::filesystem::path& path, std::size_t expected_points) {
  const std::string bytes = readFileBytes(path);
  if (bytes.size() % sizeof(uint32_t) != 0) {
    throw InputError(
        path, "truncated: " + std::to_string(bytes.size()) + " bytes is not a multiple of 4");
  }
  const std::size_t n = bytes.size() / sizeof(uint32_t);
  if (n != expected_points) {
    throw InputError(path, "has " + std::to_string(n) + " labels but the scan has " +
                               std::to_string(expected_points) + " points");
  }
  std::vector<uint32_t> labels(n);
  if (n > 0) std::memcpy(labels.data(), bytes.data(), bytes.size());
  return labels;
}

void writeLabels(const std::filesystem::path& path, const std::vector<uint32_t>& labels) {
  writeFileAtomic(path, labels.data(), labels.size() * sizeof(uint32_t));
}

}  // namespace unilips::io
