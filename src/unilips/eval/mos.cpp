#include "unilips/eval/mos.hpp"

#include <stdexcept>
#include <string>

#include "unilips/core/labels.hpp"

namespace unilips::eval {
namespace {

void checkSizes(const char* fn, size_t pred, size_t gt) {
  if (pred != gt)
    throw std::invalid_argument(std::string("MosConfusion::") + fn + ": " + std::to_string(pred) +
                                " predictions for " + std::to_string(gt) + " ground-truth labels");
}

}  // namespace

void MosConfusion::addOne(bool pred_moving, uint16_t gt_semantic) {
  if (gt_semantic == core::label::kUnlabeled || gt_semantic == core::label::kOutlier) return;
  const bool gt_moving = core::isMoving(gt_semantic);
  if (pred_moving)
    ++(gt_moving ? counts_.tp : counts_.fp);
  else
    ++(gt_moving ? counts_.fn : counts_.tn);
}

void MosConfusion::add(const std::vector<uint32_t>& pred_labels,
                       const std::vector<uint32_t>& gt_labels) {
  checkSizes("add", pred_labels.size(), gt_labels.size());
  for (size_t i = 0; i < gt_labels.size(); ++i)
    addOne(core::isMoving(core::semanticOf(pred_labels[i])), core::semanticOf(gt_labels[i]));
}

void MosConfusion::addFlags(const std::vector<uint8_t>& pred_moving,
                            const std::vector<uint32_t>& gt_labels) {
  checkSizes("addFlags", pred_moving.size(), gt_labels.size());
  for (size_t i = 0; i < gt_labels.size(); ++i)
    addOne(pred_moving[i] != 0, core::semanticOf(gt_labels[i]));
}

void MosConfusion::merge(const MosConfusion& other) {
  counts_.tp += other.counts_.tp;
  counts_.fp += other.counts_.fp;
  counts_.fn += other.counts_.fn;
  counts_.tn += other.counts_.tn;
}

double MosConfusion::iouPct() const {
  const int64_t uni = counts_.tp + counts_.fp + counts_.fn;
  return uni > 0 ? 100.0 * static_cast<double>(counts_.tp) / static_cast<double>(uni) : 0.0;
}

}  // namespace unilips::eval
