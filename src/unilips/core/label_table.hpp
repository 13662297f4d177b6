#pragma once
// A mapping from another label space (a 2D segmenter's class ids: Cityscapes, ADE20K,
// COCO-panoptic, ...) to SemanticKITTI ids. Tables live in config/label_tables/*.yaml and are
// read by io::readLabelTable.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace unilips::core {

struct LabelTableEntry {
  uint32_t source_id = 0;      // class id in the source label space
  std::string name;            // class name in the source label space
  uint16_t semantickitti = 0;  // SemanticKITTI id it maps to (0 = unlabelled)
};

class LabelTable {
 public:
  LabelTable() = default;
  // Throws std::invalid_argument on a repeated source id, a source id above 65535 or a target
  // that is not a SemanticKITTI id.
  LabelTable(std::string name, std::vector<LabelTableEntry> entries, uint16_t fallback = 0);

  const std::string& name() const { return name_; }
  const std::vector<LabelTableEntry>& entries() const { return entries_; }
  uint16_t fallback() const { return fallback_; }  // target of source ids absent from the table

  uint16_t map(uint32_t source_id) const {
    return source_id < lut_.size() ? lut_[source_id] : fallback_;
  }
  // Entry for a source class name (exact match), nullptr if none.
  const LabelTableEntry* find(std::string_view source_name) const;
  // The identity table over the SemanticKITTI ids (label maps already in SemanticKITTI ids).
  static LabelTable semanticKitti();

 private:
  std::string name_;
  std::vector<LabelTableEntry> entries_;
  uint16_t fallback_ = 0;
  std::vector<uint16_t> lut_;  // source id -> SemanticKITTI id, up to the largest source id
};

}  // namespace unilips::core
