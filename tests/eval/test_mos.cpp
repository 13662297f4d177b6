#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "unilips/core/labels.hpp"
#include "unilips/eval/mos.hpp"

namespace {

using unilips::core::makeLabel;
using unilips::eval::MosConfusion;
namespace lbl = unilips::core::label;

// One scan: 3 TP, 1 FP, 3 FN, 4 TN and 3 ignored points.
void handScan(std::vector<uint32_t>& pred, std::vector<uint32_t>& gt) {
  auto put = [&](uint32_t p, uint32_t g, int n) {
    for (int i = 0; i < n; ++i) {
      pred.push_back(p);
      gt.push_back(g);
    }
  };
  put(makeLabel(lbl::kMovingCar, 4), makeLabel(lbl::kMovingCar, 9), 3);  // TP (instances differ)
  put(lbl::kCar, lbl::kMoving, 2);                                       // FN
  put(lbl::kUnlabeled, lbl::kMovingOtherVehicle, 1);                     // FN (pred 0 = static)
  put(lbl::kMovingPerson, lbl::kCar, 1);                                 // FP
  put(lbl::kRoad, lbl::kRoad, 3);                                        // TN
  put(lbl::kUnlabeled, lbl::kBuilding, 1);                               // TN
  put(lbl::kMovingCar, lbl::kUnlabeled, 2);                              // ignored
  put(lbl::kMovingCar, lbl::kOutlier, 1);                                // ignored
}

TEST(MosConfusion, HandComputedLabels) {
  std::vector<uint32_t> pred, gt;
  handScan(pred, gt);
  MosConfusion mos;
  mos.add(pred, gt);
  const auto& c = mos.counts();
  EXPECT_EQ(c.tp, 3);
  EXPECT_EQ(c.fp, 1);
  EXPECT_EQ(c.fn, 3);
  EXPECT_EQ(c.tn, 4);
  EXPECT_TRUE(mos.defined());
  EXPECT_DOUBLE_EQ(mos.iouPct(), 100.0 * 3.0 / 7.0);
}

TEST(MosConfusion, EveryMovingIdAndTheIgnoreRule) {
  MosConfusion mos;
  std::vector<uint32_t> ids;
  for (uint32_t id = 251; id <= 259; ++id) ids.push_back(id);
  mos.add(ids, ids);
  EXPECT_EQ(mos.counts().tp, 9);
  // 250 and 260 are not moving ids; gt 0 and 1 never count, whatever the prediction.
  mos.add({250, 260, 251, 1}, {10, 40, 0, 1});
  EXPECT_EQ(mos.counts().tn, 2);
  EXPECT_EQ(mos.counts().fp, 0);
  EXPECT_EQ(mos.counts().tp + mos.counts().fp + mos.counts().fn + mos.counts().tn, 11);
  EXPECT_DOUBLE_EQ(mos.iouPct(), 100.0);
}

TEST(MosConfusion, FlagsMergeAndClear) {
  std::vector<uint32_t> pred, gt;
  handScan(pred, gt);
  std::vector<uint8_t> flags;
  for (uint32_t p : pred) flags.push_back(unilips::core::isMoving(p & 0xFFFFu) ? 255 : 0);
  MosConfusion a, b;
  a.add(pred, gt);
  b.addFlags(flags, gt);
  EXPECT_EQ(b.counts().tp, a.counts().tp);
  EXPECT_EQ(b.counts().fp, a.counts().fp);
  EXPECT_EQ(b.counts().fn, a.counts().fn);
  EXPECT_EQ(b.counts().tn, a.counts().tn);
  a.merge(b);
  EXPECT_EQ(a.counts().tp, 6);
  EXPECT_EQ(a.counts().tn, 8);
  EXPECT_DOUBLE_EQ(a.iouPct(), 100.0 * 6.0 / 14.0);  // IoU over the pooled counts
  a.clear();
  EXPECT_FALSE(a.defined());
  EXPECT_DOUBLE_EQ(a.iouPct(), 0.0);
}

TEST(MosConfusion, StaticOnlyIsUndefined) {
  MosConfusion mos;
  mos.add({lbl::kRoad, lbl::kCar}, {lbl::kRoad, lbl::kCar});
  EXPECT_EQ(mos.counts().tn, 2);
  EXPECT_FALSE(mos.defined());
  EXPECT_DOUBLE_EQ(mos.iouPct(), 0.0);
}

TEST(MosConfusion, SizeMismatchThrows) {
  MosConfusion mos;
  EXPECT_THROW(mos.add({1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(mos.addFlags({1}, {1, 2}), std::invalid_argument);
  EXPECT_EQ(mos.counts().tn + mos.counts().fn, 0);
}

}  // namespace
