#include "unilips/io/ply.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"

namespace unilips::io {
namespace fs = std::filesystem;
static_assert(std::endian::native == std::endian::little, "PLY output is little-endian");

const PlyField* PlyData::field(const std::string& name) const {
  for (const PlyField& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

void writePlyRows(const fs::path& path, std::size_t n, const std::vector<PlyProperty>& properties,
                  const std::function<void(std::size_t, uint32_t*)>& row) {
  std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
                       "\nproperty float x\nproperty float y\nproperty float z\n";
  for (const PlyProperty& p : properties) {
    if (p.name.empty() || p.name.find_first_of(" \t\r\n") != std::string::npos)
      throw std::invalid_argument(path.string() + ": PLY field \"" + p.name + "\" bad name");
    header += std::string("property ") + (p.is_float ? "float " : "uint ") + p.name + "\n";
  }
  header += "end_header\n";
  // Written a block of vertices at a time: a map of millions of points is not assembled in
  // memory a second time (8 M points with one field: 131 MB).
  const std::size_t words = 3 + properties.size();
  constexpr std::size_t kBlock = std::size_t{1} << 15;  // vertices per write
  AtomicFileWriter out(path);
  out.write(header.data(), header.size());
  std::vector<uint32_t> block(std::min(n, kBlock) * words);
  for (std::size_t first = 0; first < n; first += kBlock) {
    const std::size_t last = std::min(n, first + kBlock);
    for (std::size_t i = first; i < last; ++i) row(i, block.data() + (i - first) * words);
    out.write(reinterpret_cast<const char*>(block.data()), (last - first) * words * 4);
  }
  out.commit();
}

void writePly(const fs::path& path, const std::vector<Eigen::Vector3f>& xyz,
              const std::vector<PlyField>& fields) {
  const std::size_t n = xyz.size();
  std::vector<PlyProperty> properties;
  for (const PlyField& f : fields) {
    const auto bad = [&](const std::string& why) {
      throw std::invalid_argument(path.string() + ": PLY field \"" + f.name + "\" " + why);
    };
    if (!f.f32.empty() && !f.u32.empty()) bad("has both float and uint values");
    if (f.size() != n) {
      bad("has " + std::to_string(f.size()) + " values for " + std::to_string(n) + " points");
    }
    properties.push_back({f.name, f.isFloat()});
  }
  writePlyRows(path, n, properties, [&](std::size_t i, uint32_t* values) {
    std::memcpy(values, xyz[i].data(), 12);
    for (std::size_t k = 0; k < fields.size(); ++k)
      values[3 + k] =
          fields[k].isFloat() ? std::bit_cast<uint32_t>(fields[k].f32[i]) : fields[k].u32[i];
  });
}

PlyData readPly(const fs::path& path) {
  const std::string bytes = readFileBytes(path);
  const std::size_t end = bytes.find("end_header\n");
  if (bytes.rfind("ply\n", 0) != 0 || end == std::string::npos) {
    throw InputError(path, "not a PLY file (no \"ply\" magic or no end_header)");
  }
  std::istringstream header(bytes.substr(0, end));
  std::string line;
  std::size_t n = 0;
  bool has_vertex = false;
  std::vector<std::pair<std::string, bool>> props;  // name, is_float
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string key, a, b;
    words >> key >> a >> b;
    if (key == "ply" || key == "comment" || key.empty()) continue;
    if (key == "format") {
      if (a != "binary_little_endian") throw InputError(path, "unsupported PLY format " + a);
    } else if (key == "element") {
      if (a != "vertex" || has_vertex) throw InputError(path, "unsupported PLY element " + a);
      has_vertex = true;
      try {
        n = std::stoull(b);
      } catch (const std::exception&) {
        throw InputError(path, "bad PLY vertex count \"" + b + "\"");
      }
    } else if (key == "property") {
      const bool is_float = a == "float" || a == "float32";
      if (!is_float && a != "uint" && a != "uint32") {
        throw InputError(path, "unsupported PLY property type " + a);
      }
      props.emplace_back(b, is_float);
    } else {
      throw InputError(path, "unsupported PLY header line \"" + line + "\"");
    }
  }
  if (props.size() < 3 || props[0] != std::pair<std::string, bool>("x", true) ||
      props[1] != std::pair<std::string, bool>("y", true) ||
      props[2] != std::pair<std::string, bool>("z", true)) {
    throw InputError(path, "PLY vertex must start with float x, y, z");
  }
  const std::size_t stride = 4 * props.size();
  const std::size_t data_start = end + std::strlen("end_header\n");
  if (bytes.size() - data_start != n * stride) {
    throw InputError(path, "truncated: " + std::to_string(bytes.size() - data_start) +
                               " data bytes, expected " + std::to_string(n * stride));
  }
  PlyData out;
  out.xyz.resize(n);
  for (std::size_t k = 3; k < props.size(); ++k) {
    PlyField f{props[k].first, {}, {}};
    if (props[k].second) {
      f.f32.resize(n);
    } else {
      f.u32.resize(n);
    }
    out.fields.push_back(std::move(f));
  }
  const char* src = bytes.data() + data_start;
  for (std::size_t i = 0; i < n; ++i) {
    std::memcpy(out.xyz[i].data(), src, 12);
    src += 12;
    for (PlyField& f : out.fields) {
      std::memcpy(f.isFloat() ? static_cast<void*>(&f.f32[i]) : &f.u32[i], src, 4);
      src += 4;
    }
  }
  return out;
}

}  // namespace unilips::io
