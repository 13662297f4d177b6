// Bad predictions: wrong point counts, missing frames, unreadable or malformed files, wrong
// pose counts, an empty prediction folder. Each is an io::InputError naming the file.
#include <gtest/gtest.h>

#include <fstream>

#include "fixtures.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/scoring/evaluate.hpp"

namespace unilips::scoring::test {
namespace {
namespace fs = std::filesystem;

class Errors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gt_ = new fs::path(writeHandLog(freshDir("err_gt"))); }
  static void TearDownTestSuite() {
    fs::remove_all(*gt_);
    delete gt_;
  }
  void SetUp() override {
    pred_ = freshDir("err_pred");
    writeLabelFolder(pred_ / "labels", [](int, int k) { return uint32_t{handLabel(k)}; });
  }
  void TearDown() override { fs::remove_all(pred_); }

  // The InputError message of evaluateFolder (fails the test when none is thrown).
  std::string errorOf(const EvalOptions& options = {}) {
    try {
      evaluateFolder(pred_, *gt_, options);
    } catch (const io::InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no io::InputError";
    return "";
  }

  static fs::path* gt_;
  fs::path pred_;
};
fs::path* Errors::gt_ = nullptr;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(Errors, WrongPointCountNamesTheFileAndBothCounts) {
  const fs::path bad = pred_ / "labels" / "000007.label";
  writeLabelFile(bad, std::vector<uint32_t>(kPoints - 1, 40));
  const std::string e = errorOf();
  EXPECT_TRUE(has(e, bad.string())) << e;
  EXPECT_TRUE(has(e, "19")) << e;
  EXPECT_TRUE(has(e, "20")) << e;
}

TEST_F(Errors, MissingFrameIsAnErrorUnlessAllowed) {
  fs::remove(pred_ / "labels" / "000005.label");
  fs::remove(pred_ / "labels" / "000009.label");
  const std::string e = errorOf();
  EXPECT_TRUE(has(e, "000005")) << e;  // the first missing frame
  EXPECT_TRUE(has(e, (pred_ / "labels").string())) << e;
  EvalOptions o;
  o.allow_missing = true;
  const EvalResult r = evaluateFolder(pred_, *gt_, o);
  ASSERT_EQ(r.products.size(), 1u);
  EXPECT_EQ(r.products[0].frames, kFrames - 2);
  EXPECT_EQ(r.products[0].missing, 2);
  EXPECT_DOUBLE_EQ(r.metrics().at("semantics.miou"), 100.0);
  EXPECT_EQ(r.metrics().at("semantics.points"), 18.0 * (kFrames - 2));
}

TEST_F(Errors, ExtraPredictionFilesAreCountedAndIgnored) {
  writeLabelFile(pred_ / "labels" / "999999.label", std::vector<uint32_t>(3, 40));
  const EvalResult r = evaluateFolder(pred_, *gt_);
  EXPECT_EQ(r.products.at(0).extra, 1);
  EXPECT_DOUBLE_EQ(r.metrics().at("semantics.miou"), 100.0);
}

TEST_F(Errors, UnreadableLabelFile) {
  const fs::path bad = pred_ / "labels" / "000003.label";
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << "1234567";  // not a multiple of 4
  EXPECT_TRUE(has(errorOf(), bad.string()));
}

TEST_F(Errors, MalformedOrMiscountedPoses) {
  fs::create_directories(pred_ / "poses");
  const fs::path poses = pred_ / "poses" / "refined.txt";
  std::ofstream(poses) << "1 0 0 0 0 1 0 0 0 0 1\n";  // 11 numbers
  std::string e = errorOf();
  EXPECT_TRUE(has(e, poses.string())) << e;
  io::writeKittiPoses(poses, std::vector<Eigen::Isometry3d>(3, Eigen::Isometry3d::Identity()));
  e = errorOf();
  EXPECT_TRUE(has(e, poses.string()) && has(e, "3 poses") && has(e, "32 frames")) << e;
  EvalOptions o;
  o.poses_file = "poses/nope.txt";
  e = errorOf(o);
  EXPECT_TRUE(has(e, (pred_ / "poses" / "nope.txt").string())) << e;
}

TEST_F(Errors, EmptyPredictionFolderAndMissingFolders) {
  fs::remove_all(pred_ / "labels");
  EXPECT_TRUE(has(errorOf(), pred_.string()));
  EXPECT_THROW(evaluateFolder(pred_ / "nope", *gt_), io::InputError);
  EXPECT_THROW(evaluateFolder(pred_, pred_ / "no_log"), io::InputError);
}

}  // namespace
}  // namespace unilips::scoring::test
