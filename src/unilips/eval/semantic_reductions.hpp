#pragma once
// The paper's reduced label sets after KITTI-360 (METRICS.md): 11 classes and 6 categories,
// as groups of the SemanticKITTI 19 training classes (config/semantic_reductions.yaml lists
// the same tables and says which choices are ours). IoU per group from the 20 x 20 confusion
// matrix with its rows and columns summed per group; a group absent from both prediction and
// truth is undefined and left out of the mean.
#include <array>
#include <string>
#include <vector>

#include "unilips/eval/semantic.hpp"

namespace unilips::eval {

struct Reduction {
  std::string name;                           // "classes11" | "categories6"
  std::vector<std::string> groups;            // group names, index g-1 for group g
  std::array<int, kNumTrainClasses> group{};  // training id -> group 1..G (0 = ignored)
};

const Reduction& classes11();
const Reduction& categories6();

// IoUResult over the groups: iou_pct[g] for g = 1..G, miou_pct over the defined groups.
IoUResult computeReducedIoU(const ConfusionMatrix& cm, const Reduction& reduction);

}  // namespace unilips::eval
