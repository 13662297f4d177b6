#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "unilips/core/labels.hpp"
#include "unilips/image/label_image.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/label_table_file.hpp"

namespace unilips {
namespace {

namespace fs = std::filesystem;

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("unilips_test_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(LabelTable, MapsListedIdsAndFallsBackForOthers) {
  const core::LabelTable t("toy", {{0, "road", 40}, {3, "car", 10}, {7, "sky", 0}}, 70);
  EXPECT_EQ(t.map(0), 40);
  EXPECT_EQ(t.map(3), 10);
  EXPECT_EQ(t.map(7), 0);
  EXPECT_EQ(t.map(1), 70);      // a gap in the table
  EXPECT_EQ(t.map(40000), 70);  // beyond the largest id
  ASSERT_NE(t.find("car"), nullptr);
  EXPECT_EQ(t.find("car")->source_id, 3u);
  EXPECT_EQ(t.find("bus"), nullptr);
}

TEST(LabelTable, RejectsRepeatedIdsAndUnknownTargets) {
  EXPECT_THROW(core::LabelTable("t", {{1, "a", 40}, {1, "b", 10}}), std::invalid_argument);
  EXPECT_THROW(core::LabelTable("t", {{1, "a", 41}}), std::invalid_argument);
  EXPECT_THROW(core::LabelTable("t", {{70000, "a", 40}}), std::invalid_argument);
}

TEST(LabelTable, IdentityOverSemanticKitti) {
  const auto t = core::LabelTable::semanticKitti();
  for (uint16_t id : core::knownLabels()) EXPECT_EQ(t.map(id), id);
  EXPECT_EQ(t.map(2), 0);  // not a SemanticKITTI id
}

TEST(LabelTableFile, ReadsIdsAndClassNames) {
  const fs::path p = writeTemp("table.yaml",
                               "name: toy\nfallback: 0\nclasses:\n"
                               "  - {id: 0, name: road, semantickitti: 40}\n"
                               "  - {id: 1, name: tree, semantickitti: vegetation}\n");
  const auto t = io::readLabelTable(p);
  EXPECT_EQ(t.name(), "toy");
  EXPECT_EQ(t.map(0), 40);
  EXPECT_EQ(t.map(1), 70);
  EXPECT_EQ(t.map(2), 0);
}

TEST(LabelTableFile, ErrorsNameTheFileAndTheEntry) {
  const fs::path p = writeTemp("bad_table.yaml",
                               "classes:\n  - {id: 0, semantickitti: 40}\n"
                               "  - {id: 1, semantickitti: flying-saucer}\n");
  try {
    io::readLabelTable(p);
    FAIL() << "expected InputError";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), p);
    EXPECT_NE(std::string(e.what()).find("classes[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flying-saucer"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::readLabelTable(writeTemp("dup.yaml",
                                            "classes:\n  - {id: 0, semantickitti: 40}\n"
                                            "  - {id: 0, semantickitti: 10}\n")),
               io::InputError);
  EXPECT_THROW(io::readLabelTable(writeTemp("nolist.yaml", "name: x\n")), io::InputError);
  EXPECT_THROW(io::readLabelTable(fs::temp_directory_path() / "no_such_table.yaml"),
               io::InputError);
}

TEST(MapLabelImage, Maps8And16BitImages) {
  const core::LabelTable t("toy", {{0, "road", 40}, {2, "car", 10}, {300, "tree", 70}}, 0);
  cv::Mat a8 = (cv::Mat_<uint8_t>(2, 2) << 0, 2, 1, 0);
  const cv::Mat m8 = image::mapLabelImage(a8, t);
  ASSERT_EQ(m8.type(), CV_16UC1);
  EXPECT_EQ(m8.at<uint16_t>(0, 0), 40);
  EXPECT_EQ(m8.at<uint16_t>(0, 1), 10);
  EXPECT_EQ(m8.at<uint16_t>(1, 0), 0);
  cv::Mat a16 = (cv::Mat_<uint16_t>(1, 2) << 300, 2);
  const cv::Mat m16 = image::mapLabelImage(a16, t);
  EXPECT_EQ(m16.at<uint16_t>(0, 0), 70);
  EXPECT_EQ(m16.at<uint16_t>(0, 1), 10);
  EXPECT_THROW(image::mapLabelImage(cv::Mat(2, 2, CV_8UC3), t), std::invalid_argument);
}

}  // namespace
}  // namespace unilips
