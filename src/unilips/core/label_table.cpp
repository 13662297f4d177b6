#include "unilips/core/label_table.hpp"

#include <algorithm>
#include <stdexcept>

#include "unilips/core/labels.hpp"

namespace unilips::core {

LabelTable::LabelTable(std::string name, std::vector<LabelTableEntry> entries, uint16_t fallback)
    : name_(std::move(name)), entries_(std::move(entries)), fallback_(fallback) {
  if (fallback_ != 0 && !isKnownLabel(fallback_))
    throw std::invalid_argument("label table " + name_ + ": fallback " + std::to_string(fallback_) +
                                " is not a SemanticKITTI id");
  uint32_t max_id = 0;
  for (const auto& e : entries_) {
    if (e.source_id > 0xFFFFu)
      throw std::invalid_argument("label table " + name_ + ": source id " +
                                  std::to_string(e.source_id) + " is above 65535");
    if (e.semantickitti != 0 && !isKnownLabel(e.semantickitti))
      throw std::invalid_argument("label table " + name_ + ": class '" + e.name + "' maps to " +
                                  std::to_string(e.semantickitti) +
                                  ", which is not a SemanticKITTI id");
    max_id = std::max(max_id, e.source_id);
  }
  if (!entries_.empty()) lut_.assign(max_id + 1, fallback_);
  std::vector<bool> seen(lut_.size(), false);
  for (const auto& e : entries_) {
    if (seen[e.source_id])
      throw std::invalid_argument("label table " + name_ + ": source id " +
                                  std::to_string(e.source_id) + " appears twice");
    seen[e.source_id] = true;
    lut_[e.source_id] = e.semantickitti;
  }
}

const LabelTableEntry* LabelTable::find(std::string_view source_name) const {
  for (const auto& e : entries_)
    if (e.name == source_name) return &e;
  return nullptr;
}

LabelTable LabelTable::semanticKitti() {
  std::vector<LabelTableEntry> entries;
  for (uint16_t id : knownLabels()) entries.push_back({id, std::string(labelName(id)), id});
  return LabelTable("semantickitti", std::move(entries), 0);
}

}  // namespace unilips::core
