#pragma once
// Binary little-endian PLY point files: float x, y, z plus named per-point fields, each either
// float32 ("property float NAME") or uint32 ("property uint NAME"). Used for maps
// (x y z label static_probability). readPly reads exactly this subset back.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace unilips::io {

struct PlyField {
  std::string name;           // property name, no spaces
  std::vector<float> f32;     // filled for float fields
  std::vector<uint32_t> u32;  // filled for uint fields (exactly one of the two is non-empty;
                              // with zero points both are empty and the field reads as uint)
  bool isFloat() const { return !f32.empty(); }
  std::size_t size() const { return isFloat() ? f32.size() : u32.size(); }
};

struct PlyData {
  std::vector<Eigen::Vector3f> xyz;                      // metres
  std::vector<PlyField> fields;                          // in file order
  const PlyField* field(const std::string& name) const;  // nullptr when absent
};

// Throws std::invalid_argument when a field has a bad name, both or neither of f32/u32 filled
// (only allowed when xyz is empty), or a length other than xyz.size(). Atomic.
void writePly(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& xyz,
              const std::vector<PlyField>& fields = {});

// A per-point property after x y z in writePlyRows: its name (no spaces) and type.
struct PlyProperty {
  std::string name;
  bool is_float = false;  // float32, else uint32
};

// The same format, n vertices filled one at a time, for a writer that selects or converts its
// points as it goes instead of copying them into columns first: row(i, values) writes vertex
// i's x, y, z and then one value per property (the float bits or the uint32) into values[0,
// 3 + properties.size()); it is called for i = 0 .. n - 1 in order. Throws
// std::invalid_argument on a bad property name, and what row throws. Atomic.
void writePlyRows(const std::filesystem::path& path, std::size_t n,
                  const std::vector<PlyProperty>& properties,
                  const std::function<void(std::size_t, uint32_t* values)>& row);

// Throws InputError on anything outside the written subset (ascii, lists, other types, faces,
// x y z not first) and on truncated data.
PlyData readPly(const std::filesystem::path& path);

}  // namespace unilips::io
