#include "unilips/eval/semantic.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace unilips::eval {
namespace {

constexpr int kMaxRawId = 260;  // raw ids >= this are not in the SemanticKITTI table

// semantic-kitti.yaml `learning_map`, as a dense table over raw ids 0..259.
constexpr std::array<uint8_t, kMaxRawId> makeLearningMap() {
  std::array<uint8_t, kMaxRawId> m{};  // every id not listed -> 0
  m[10] = 1;                           // car
  m[11] = 2;                           // bicycle
  m[13] = 5;                           // bus -> other-vehicle
  m[15] = 3;                           // motorcycle
  m[16] = 5;                           // on-rails -> other-vehicle
  m[18] = 4;                           // truck
  m[20] = 5;                           // other-vehicle
  m[30] = 6;                           // person
  m[31] = 7;                           // bicyclist
  m[32] = 8;                           // motorcyclist
  m[40] = 9;                           // road
  m[44] = 10;                          // parking
  m[48] = 11;                          // sidewalk
  m[49] = 12;                          // other-ground
  m[50] = 13;                          // building
  m[51] = 14;                          // fence
  m[60] = 9;                           // lane-marking -> road
  m[70] = 15;                          // vegetation
  m[71] = 16;                          // trunk
  m[72] = 17;                          // terrain
  m[80] = 18;                          // pole
  m[81] = 19;                          // traffic-sign
  m[252] = 1;                          // moving-car -> car
  m[253] = 7;                          // moving-bicyclist -> bicyclist
  m[254] = 6;                          // moving-person -> person
  m[255] = 8;                          // moving-motorcyclist -> motorcyclist
  m[256] = 5;                          // moving-on-rails -> other-vehicle
  m[257] = 5;                          // moving-bus -> other-vehicle
  m[258] = 4;                          // moving-truck -> truck
  m[259] = 5;                          // moving-other-vehicle -> other-vehicle
  // 0 unlabeled, 1 outlier, 52 other-structure, 99 other-object, 251 moving -> 0.
  return m;
}
constexpr std::array<uint8_t, kMaxRawId> kLearningMap = makeLearningMap();

constexpr std::array<std::string_view, kNumTrainClasses> kTrainNames{
    "unlabeled", "car",          "bicycle", "motorcycle", "truck",    "other-vehicle", "person",
    "bicyclist", "motorcyclist", "road",    "parking",    "sidewalk", "other-ground",  "building",
    "fence",     "vegetation",   "trunk",   "terrain",    "pole",     "traffic-sign"};

inline int mapRaw(uint16_t raw) {
  return raw < kMaxRawId ? kLearningMap[raw] : 0;
}

}  // namespace

int learningMap(uint16_t raw_id) {
  return mapRaw(raw_id);
}

std::string_view trainClassName(int train_id) {
  if (train_id < 0 || train_id >= kNumTrainClasses) return "invalid";
  return kTrainNames[train_id];
}

void ConfusionMatrix::add(uint16_t pred_raw, uint16_t gt_raw) {
  addTrain(mapRaw(pred_raw), mapRaw(gt_raw));
}

void ConfusionMatrix::addLabels(const std::vector<uint32_t>& pred,
                                const std::vector<uint32_t>& gt) {
  if (pred.size() != gt.size())
    throw std::invalid_argument("ConfusionMatrix::addLabels: " + std::to_string(pred.size()) +
                                " predicted labels for " + std::to_string(gt.size()) +
                                " ground-truth labels");
  for (size_t i = 0; i < pred.size(); ++i)
    addTrain(mapRaw(static_cast<uint16_t>(pred[i] & 0xFFFFu)),
             mapRaw(static_cast<uint16_t>(gt[i] & 0xFFFFu)));
}

void ConfusionMatrix::addImages(const cv::Mat& pred, const cv::Mat& gt) {
  if (pred.type() != CV_16UC1 || gt.type() != CV_16UC1)
    throw std::invalid_argument("ConfusionMatrix::addImages: label images must be CV_16UC1");
  if (pred.size() != gt.size())
    throw std::invalid_argument("ConfusionMatrix::addImages: prediction is " +
                                std::to_string(pred.cols) + "x" + std::to_string(pred.rows) +
                                ", ground truth " + std::to_string(gt.cols) + "x" +
                                std::to_string(gt.rows));
  for (int r = 0; r < gt.rows; ++r) {
    const uint16_t* p = pred.ptr<uint16_t>(r);
    const uint16_t* g = gt.ptr<uint16_t>(r);
    for (int c = 0; c < gt.cols; ++c) addTrain(mapRaw(p[c]), mapRaw(g[c]));
  }
}

void ConfusionMatrix::merge(const ConfusionMatrix& other) {
  for (int p = 0; p < kNumTrainClasses; ++p)
    for (int g = 0; g < kNumTrainClasses; ++g) counts_[p][g] += other.counts_[p][g];
}

int64_t ConfusionMatrix::total() const {
  int64_t n = 0;
  for (const auto& row : counts_)
    for (int64_t v : row) n += v;
  return n;
}

IoUResult computeIoU(const ConfusionMatrix& cm) {
  IoUResult res;
  double sum = 0.0;
  for (int c = 1; c < kNumTrainClasses; ++c) {
    const int64_t tp = cm.at(c, c);
    int64_t row = 0, col = 0;  // row: predicted c (TP + FP), col: truth c (TP + FN)
    for (int k = 0; k < kNumTrainClasses; ++k) {
      row += cm.at(c, k);
      col += cm.at(k, c);
    }
    const int64_t uni = row + col - tp;  // TP + FP + FN
    if (uni == 0) continue;
    res.defined[c] = true;
    res.iou_pct[c] = 100.0 * static_cast<double>(tp) / static_cast<double>(uni);
    sum += res.iou_pct[c];
    ++res.num_defined;
  }
  res.miou_pct = res.num_defined > 0 ? sum / res.num_defined : 0.0;
  return res;
}

}  // namespace unilips::eval
