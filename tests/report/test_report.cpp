// writeReport end to end: a short simulated drive through the pipeline, then the report of its
// run folder: every picture written, decodable and of the expected size, the index page linking
// exactly the written pictures; pictures whose inputs are missing are left out and said so;
// malformed inputs name the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "unilips/io/error.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/run.hpp"
#include "unilips/report/report.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::set<std::string> linkedPictures(const std::string& html) {
  std::set<std::string> out;
  const std::regex src("src=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator();
       ++it)
    out.insert((*it)[1]);
  return out;
}

std::set<std::string> pngFiles(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") out.insert(e.path().filename().string());
  return out;
}

class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = fs::temp_directory_path() / ("unilips_report_" + std::to_string(::getpid()));
    sim::SimConfig c;
    c.frames = 12;
    c.world.seed = 3;
    c.world.traffic_density = 2;
    c.overwrite = true;
    sim::simulate(c, base_ / "drive");
    pipeline::runPipeline(base_ / "drive", base_ / "run", {});
  }
  static void TearDownTestSuite() { fs::remove_all(base_); }
  static fs::path base_;
};
fs::path Report::base_;

}  // namespace

TEST_F(Report, WritesEveryPictureAndAnIndexLinkingExactlyThem) {
  const fs::path dir = base_ / "run/report";
  const report::ReportSettings s;
  const report::ReportResult r = report::writeReport(base_ / "run", base_ / "drive", dir, s);
  std::printf("report of a 12-frame run: %.2f s\n", r.seconds);
  const std::vector<std::string> expected{"birds_eye.png", "scan_labels.png", "depth.png",
                                          "class_iou.png"};
  EXPECT_EQ(r.pictures, expected);
  EXPECT_TRUE(r.skipped.empty()) << r.skipped.front();
  EXPECT_EQ(r.frame, "0000000006");  // the middle frame
  EXPECT_EQ(r.index, dir / "index.html");
  EXPECT_FALSE(fs::exists(base_ / "run/report.partial"));

  // Expected sizes from the layouts.
  const auto seq = io::openSequence(base_ / "drive");
  const core::Camera& cam = seq->cameras().at(0);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const auto& T : io::readKittiPoses(base_ / "run/poses/refined.txt")) {
    lo = lo.cwiseMin(T.translation().head<2>());
    hi = hi.cwiseMax(T.translation().head<2>());
  }
  const auto& b = s.birds_eye;
  const report::BevView view =
      report::BevView::fit(lo, hi, b.margin_m, b.max_side_px, b.min_side_px);
  const std::map<std::string, cv::Size> sizes{
      {"birds_eye.png", {view.width_px + b.legend_width_px, view.height_px}},
      {"depth.png", {cam.width, 2 * (s.depth.title_px + cam.height) + s.depth.bar_height_px + 44}},
      {"class_iou.png",
       {s.bars.name_px + s.bars.bar_px + s.bars.value_px + 24,
        s.bars.title_px + 19 * s.bars.row_px + s.bars.footer_px}}};
  for (const std::string& f : expected) {
    const cv::Mat m = cv::imread((dir / f).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(m.empty()) << f;
    EXPECT_EQ(m.type(), CV_8UC3) << f;
    if (sizes.count(f)) {
      EXPECT_EQ(m.size(), sizes.at(f)) << f;
    }
  }
  const cv::Mat scan = cv::imread((dir / "scan_labels.png").string());
  EXPECT_EQ(scan.cols, 2 * s.scan.panel_px + s.scan.gap_px);  // ground truth beside it
  EXPECT_GT(scan.rows, s.scan.title_px + s.scan.panel_px);

  const std::string html = readText(dir / "index.html");
  EXPECT_EQ(linkedPictures(html), std::set<std::string>(expected.begin(), expected.end()));
  EXPECT_EQ(pngFiles(dir), std::set<std::string>(expected.begin(), expected.end()));
  EXPECT_NE(html.find("semantics.miou_final"), std::string::npos);  // the headline table
  EXPECT_NE(html.find("mos.iou"), std::string::npos);

  // Again, with the input log taken from run.yaml: the folder is replaced, same pictures.
  const report::ReportResult again = report::writeReport(base_ / "run", "", dir, s);
  EXPECT_EQ(again.pictures, expected);
  EXPECT_EQ(pngFiles(dir), std::set<std::string>(expected.begin(), expected.end()));
}

TEST_F(Report, AMissingMapLeavesItsPictureOutAndSaysSo) {
  // A run folder without map/ (e.g. a run stopped before fusion): the other pictures remain.
  const fs::path run = base_ / "no_map", dir = base_ / "no_map_report";
  fs::create_directories(run);
  for (const char* sub : {"labels", "poses", "dense", "boxes"})
    fs::copy(base_ / "run" / sub, run / sub, fs::copy_options::recursive);
  fs::copy_file(base_ / "run/metrics.json", run / "metrics.json");
  const report::ReportResult r = report::writeReport(run, base_ / "drive", dir);
  const std::vector<std::string> expected{"scan_labels.png", "depth.png", "class_iou.png"};
  EXPECT_EQ(r.pictures, expected);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_NE(r.skipped[0].find("birds_eye.png"), std::string::npos);
  EXPECT_NE(r.skipped[0].find("map/refined.ply"), std::string::npos);
  const std::string html = readText(dir / "index.html");
  EXPECT_EQ(linkedPictures(html), std::set<std::string>(expected.begin(), expected.end()));
  EXPECT_NE(html.find("map/refined.ply"), std::string::npos);  // the page says why

  // Without the log (no run.yaml to find it): only the pictures of the run's own files.
  const report::ReportResult alone = report::writeReport(run, "", base_ / "alone");
  EXPECT_EQ(alone.pictures, (std::vector<std::string>{"depth.png", "class_iou.png"}));
  EXPECT_EQ(alone.frame, "0000000006");  // from labels/
  EXPECT_EQ(alone.skipped.size(), 2u);
}

TEST_F(Report, MalformedInputsNameTheFile) {
  const fs::path run = base_ / "broken";
  fs::create_directories(run / "map");
  std::ofstream(run / "map/refined.ply") << "not a ply file\n";
  try {
    report::writeReport(run, base_ / "drive", base_ / "broken_report");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path().filename(), "refined.ply");
    EXPECT_NE(std::string(e.what()).find("refined.ply"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(base_ / "broken_report"));  // nothing half written
  EXPECT_FALSE(fs::exists(base_ / "broken_report.partial"));

  fs::remove_all(run / "map");
  std::ofstream(run / "metrics.json") << "{\"semantics.miou_final\": 3";
  EXPECT_THROW(report::writeReport(run, base_ / "drive", base_ / "broken_report"), io::InputError);
  EXPECT_THROW(report::writeReport(base_ / "missing", base_ / "drive", base_ / "r"),
               io::InputError);
  EXPECT_THROW(report::writeReport(base_ / "run", base_ / "missing", base_ / "r"), io::InputError);
  // A folder that is not an earlier report is never replaced.
  EXPECT_THROW(report::writeReport(base_ / "run", base_ / "drive", base_ / "run/labels"),
               std::runtime_error);
  EXPECT_TRUE(fs::exists(base_ / "run/labels/0000000000.label"));
}
