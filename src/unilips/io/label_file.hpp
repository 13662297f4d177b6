#pragma once
// SemanticKITTI .label files: one uint32 per point (lower 16 bits semantic id, upper 16 bits
// instance id), little-endian, in scan order, no header.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace unilips::io {

// Throws InputError on a missing file, a size that is not a multiple of 4 bytes, or a count
// other than expected_points ("has N labels but the scan has M points").
std::vector<uint32_t> readLabels(const std::filesystem::path& path, std::size_t expected_points);

void writeLabels(const std::filesystem::path& path, const std::vector<uint32_t>& labels);  // atomic

}  // namespace unilips::io
