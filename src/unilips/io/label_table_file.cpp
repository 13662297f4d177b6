#include "unilips/io/label_table_file.hpp"

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "unilips/core/labels.hpp"
#include "unilips/io/error.hpp"

namespace unilips::io {
namespace {

uint16_t semanticKittiId(const YAML::Node& node, const std::filesystem::path& path,
                         const std::string& where) {
  const auto text = node.as<std::string>();
  if (const auto id = core::parseLabel(text)) return *id;
  throw InputError(path, where + ": '" + text + "' is not a SemanticKITTI id or class name");
}

core::LabelTable parseLabelTable(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw InputError(path, std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap() || !root["classes"] || !root["classes"].IsSequence())
    throw InputError(path, "expected a map with a 'classes' list");
  const std::string name = root["name"] ? root["name"].as<std::string>() : path.stem().string();
  const uint16_t fallback =
      root["fallback"] ? semanticKittiId(root["fallback"], path, "fallback") : uint16_t{0};
  std::vector<core::LabelTableEntry> entries;
  std::size_t i = 0;
  for (const auto& c : root["classes"]) {
    const std::string where = "classes[" + std::to_string(i++) + "]";
    if (!c.IsMap() || !c["id"] || !c["semantickitti"])
      throw InputError(path, where + ": needs 'id' and 'semantickitti'");
    core::LabelTableEntry e;
    try {
      const long id = c["id"].as<long>();
      if (id < 0 || id > 0xFFFF) throw InputError(path, where + ": id out of range 0..65535");
      e.source_id = static_cast<uint32_t>(id);
    } catch (const YAML::Exception&) {
      throw InputError(path, where + ": id is not an integer");
    }
    e.name = c["name"] ? c["name"].as<std::string>() : std::to_string(e.source_id);
    e.semantickitti = semanticKittiId(c["semantickitti"], path, where);
    entries.push_back(std::move(e));
  }
  try {
    return core::LabelTable(name, std::move(entries), fallback);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, e.what());
  }
}

}  // namespace

core::LabelTable readLabelTable(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "label table not found");
  try {
    return parseLabelTable(path);
  } catch (const YAML::Exception& e) {  // a value of the wrong kind (a list where a name goes)
    throw InputError(path, std::string("malformed label table: ") + e.what());
  }
}

}  // namespace unilips::io
