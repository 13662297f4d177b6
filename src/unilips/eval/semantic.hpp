#pragma once
// SemanticKITTI semantic-segmentation metric (../shared/METRICS.md): raw label ids are mapped
// through the devkit's `learning_map` to 20 training ids (0 = ignored), a confusion matrix is
// accumulated over points or pixels, and IoU_c = TP / (TP + FP + FN) is reported per class with
// the mean over classes 1-19.
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string_view>
#include <vector>

namespace unilips::eval {

inline constexpr int kNumTrainClasses = 20;  // 0 = unlabeled/ignored, 1..19 evaluated

// SemanticKITTI `learning_map` (semantic-kitti.yaml): raw id -> training id 0..19. Ids outside
// the table (not in the SemanticKITTI label list, e.g. 251 "moving") map to 0.
int learningMap(uint16_t raw_id);
// Training-class name ("car", "traffic-sign", ...; 0 = "unlabeled"); "invalid" out of range.
std::string_view trainClassName(int train_id);

// 20x20 confusion matrix over training ids. Convention (as in the semantic-kitti-api devkit):
// ROWS = PREDICTION, COLUMNS = GROUND TRUTH; at(p, g) counts samples predicted p with truth g.
// Samples whose ground truth maps to 0 are ignored (never counted), so column 0 stays zero. A
// prediction of 0 on a labelled sample is kept (row 0) and counts as a false negative of the
// ground-truth class.
class ConfusionMatrix {
 public:
  // One sample given as raw SemanticKITTI ids (moving-* ids are fine: 252 counts as car).
  void add(uint16_t pred_raw, uint16_t gt_raw);
  // Label words of one scan (lower 16 bits semantic, upper 16 bits instance, the latter ignored).
  // Throws std::invalid_argument when the sizes differ.
  void addLabels(const std::vector<uint32_t>& pred, const std::vector<uint32_t>& gt);
  // CV_16U single-channel label images of equal size (raw SemanticKITTI ids per pixel).
  // Throws std::invalid_argument on a type or size mismatch.
  void addImages(const cv::Mat& pred, const cv::Mat& gt);
  // Add the counts of another matrix (e.g. per-frame matrices into a split total).
  void merge(const ConfusionMatrix& other);
  void clear() { counts_ = {}; }

  // Count predicted `pred_train` with truth `gt_train` (training ids 0..19).
  int64_t at(int pred_train, int gt_train) const { return counts_[pred_train][gt_train]; }
  // Samples counted so far (labelled ground truth only).
  int64_t total() const;

 private:
  void addTrain(int pred_train, int gt_train) {
    if (gt_train != 0) ++counts_[pred_train][gt_train];
  }
  std::array<std::array<int64_t, kNumTrainClasses>, kNumTrainClasses> counts_{};
};

struct IoUResult {
  std::array<double, kNumTrainClasses> iou_pct{};  // IoU per training id in % (index 0 unused)
  std::array<bool, kNumTrainClasses> defined{};    // false: TP + FP + FN == 0 (absent from both)
  double miou_pct = 0.0;  // mean over the defined classes among 1..19, in %; 0 if none defined
  int num_defined = 0;    // how many of the classes 1..19 entered the mean
};

// Per-class IoU and mIoU. Rule (METRICS.md): a class absent from both prediction and ground
// truth (over the counted samples) is undefined and left out of the mean.
IoUResult computeIoU(const ConfusionMatrix& cm);

}  // namespace unilips::eval
