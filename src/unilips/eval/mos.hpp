#pragma once
// SemanticKITTI-MOS metric (../shared/METRICS.md, "Moving-object segmentation"): points are
// binary moving / static; moving = raw semantic ids 251-259, static = every other labelled id,
// ground truth unlabeled (0) or outlier (1) is ignored. IoU_moving = TP / (TP + FP + FN) over
// all points added so far (accumulate a whole split, then read the IoU once).
#include <cstdint>
#include <vector>

namespace unilips::eval {

struct MosCounts {
  int64_t tp = 0;  // predicted moving, truth moving
  int64_t fp = 0;  // predicted moving, truth static
  int64_t fn = 0;  // predicted static, truth moving
  int64_t tn = 0;  // predicted static, truth static
};

class MosConfusion {
 public:
  // Label words of one scan (lower 16 bits semantic, upper 16 instance, the latter ignored). A
  // prediction is moving iff its semantic id is 251-259; any other prediction, unlabeled (0)
  // included, counts as static (as in the devkit, only ground-truth-ignored points are
  // dropped). Throws std::invalid_argument when the sizes differ.
  void add(const std::vector<uint32_t>& pred_labels, const std::vector<uint32_t>& gt_labels);
  // Binary predictions (non-zero = moving) against ground-truth label words. Throws
  // std::invalid_argument when the sizes differ.
  void addFlags(const std::vector<uint8_t>& pred_moving, const std::vector<uint32_t>& gt_labels);
  void merge(const MosConfusion& other);
  void clear() { counts_ = {}; }

  // IoU of the moving class in %. Rule: 0 when TP + FP + FN == 0 (no moving point predicted or
  // present); check defined() to tell that case from a real 0.
  double iouPct() const;
  bool defined() const { return counts_.tp + counts_.fp + counts_.fn > 0; }
  const MosCounts& counts() const { return counts_; }

 private:
  void addOne(bool pred_moving, uint16_t gt_semantic);
  MosCounts counts_;
};

}  // namespace unilips::eval
