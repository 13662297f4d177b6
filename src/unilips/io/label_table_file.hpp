#pragma once
// Label tables as YAML (config/label_tables/*.yaml):
//
//   name: cityscapes          # the source label space
//   fallback: 0               # target of source ids absent from the table (0 = unlabelled)
//   classes:                  # one entry per source class
//     - {id: 0, name: road, semantickitti: 40}
//
// `semantickitti` may also be a SemanticKITTI class name (e.g. `road`).
#include <filesystem>

#include "unilips/core/label_table.hpp"

namespace unilips::io {

// Throws InputError naming the file and the entry on a malformed table.
core::LabelTable readLabelTable(const std::filesystem::path& path);

}  // namespace unilips::io
