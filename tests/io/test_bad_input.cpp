// Bad input gets an InputError naming the file and the problem. Fixtures are built in a temp
// folder from the real recordings (symlinks for untouched files, copies for corrupted ones).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "io_test_util.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/kitti_calib.hpp"
#include "unilips/io/kitti_odometry.hpp"
#include "unilips/io/kitti_raw.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/oxts.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/timestamps.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::vector<std::string> readLines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

void writeLines(const fs::path& path, const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  writeText(path, text);
}

// Copies a (read-only) recording file so that the test can corrupt it.
void copyWritable(const fs::path& from, const fs::path& to) {
  fs::copy_file(from, to);
  fs::permissions(to, fs::perms::owner_write, fs::perm_options::add);
}

// tmp/2011_09_26/drive: the real drive, files symlinked; calibration in the date folder if asked.
fs::path rawFixture(const TempDir& tmp, bool with_calib) {
  const fs::path date = tmp / "2011_09_26";
  const fs::path drive = date / "drive";
  for (const char* stream : {"velodyne_points", "image_02", "oxts"}) {
    fs::create_directories(drive / stream / "data");
    for (const auto& e : fs::directory_iterator(rawDrive() / stream / "data")) {
      fs::create_symlink(e.path(), drive / stream / "data" / e.path().filename());
    }
    for (const auto& e : fs::directory_iterator(rawDrive() / stream)) {
      if (e.is_regular_file()) copyWritable(e.path(), drive / stream / e.path().filename());
    }
  }
  if (with_calib) {
    for (const char* f :
         {"calib_cam_to_cam.txt", "calib_velo_to_cam.txt", "calib_imu_to_velo.txt"}) {
      copyWritable(rawDateDir() / f, date / f);
    }
  }
  return drive;
}

// A copy of real frame 0 that can be corrupted.
fs::path copyOfFrame(const TempDir& tmp) {
  const fs::path p = tmp / "0000000000.bin";
  copyWritable(rawDrive() / "velodyne_points/data/0000000000.bin", p);
  return p;
}

TEST(BadInput, TruncatedBin) {
  TempDir tmp;
  const fs::path bin = copyOfFrame(tmp);
  const auto size = fs::file_size(bin);
  fs::resize_file(bin, size - 6);
  const std::string msg = inputErrorOf([&] { readKittiBin(bin); });
  EXPECT_TRUE(contains(msg, bin.string())) << msg;
  EXPECT_TRUE(
      contains(msg, "truncated: " + std::to_string(size - 6) + " bytes is not a multiple of 16"))
      << msg;
}

TEST(BadInput, TruncatedBinInsideASequence) {
  TempDir tmp;
  const fs::path drive = rawFixture(tmp, true);
  const fs::path bin = drive / "velodyne_points/data/0000000003.bin";
  fs::remove(bin);
  copyWritable(rawDrive() / "velodyne_points/data/0000000003.bin", bin);
  fs::resize_file(bin, fs::file_size(bin) - 1);
  const KittiRawSequence seq(drive);  // opening reads no scan
  EXPECT_NO_THROW(seq.scan(2));
  const std::string msg = inputErrorOf([&] { seq.scan(3); });
  EXPECT_TRUE(contains(msg, bin.string()) && contains(msg, "truncated")) << msg;
}

TEST(BadInput, LabelCountDoesNotMatchScan) {
  TempDir tmp;
  const fs::path seq_dir = tmp / "sequences/00";
  fs::create_directories(seq_dir / "velodyne");
  fs::create_directories(seq_dir / "labels");
  for (const char* f : {"calib.txt", "times.txt", "poses.txt"}) {
    copyWritable(semanticKittiSeq() / f, seq_dir / f);
  }
  for (const char* stem : {"000000", "000001", "000002"}) {
    fs::create_symlink(semanticKittiSeq() / "velodyne" / (std::string(stem) + ".bin"),
                       seq_dir / "velodyne" / (std::string(stem) + ".bin"));
    copyWritable(semanticKittiSeq() / "labels" / (std::string(stem) + ".label"),
                 seq_dir / "labels" / (std::string(stem) + ".label"));
  }
  const fs::path label = seq_dir / "labels/000001.label";
  const std::size_t points = fs::file_size(seq_dir / "velodyne/000001.bin") / 16;
  fs::resize_file(label, (points - 2) * 4);
  const KittiOdometrySequence seq(seq_dir);
  EXPECT_TRUE(seq.labels(0).has_value());
  const std::string msg = inputErrorOf([&] { seq.labels(1); });
  EXPECT_TRUE(contains(msg, label.string())) << msg;
  EXPECT_TRUE(contains(msg, "has " + std::to_string(points - 2) + " labels but the scan has " +
                                std::to_string(points) + " points"))
      << msg;
  // A length that is not a whole number of labels.
  fs::resize_file(label, points * 4 - 3);
  EXPECT_TRUE(contains(inputErrorOf([&] { readLabels(label, points); }), "not a multiple of 4"));
}

TEST(BadInput, MissingCalibrationFile) {
  TempDir tmp;
  const fs::path drive = rawFixture(tmp, false);
  const std::string msg = inputErrorOf([&] { KittiRawSequence seq(drive); });
  EXPECT_TRUE(contains(msg, (drive / "calib_cam_to_cam.txt").string())) << msg;
  EXPECT_TRUE(contains(msg, "missing calibration file")) << msg;
}

TEST(BadInput, MalformedCalibrationValueCount) {
  TempDir tmp;
  const fs::path drive = rawFixture(tmp, true);
  const fs::path calib = drive.parent_path() / "calib_velo_to_cam.txt";
  std::vector<std::string> lines = readLines(calib);
  for (std::string& l : lines) {
    if (l.rfind("T:", 0) == 0) l = "T: -4.069766e-03 -7.631618e-02";  // one value missing
  }
  fs::remove(calib);
  writeLines(calib, lines);
  const std::string msg = inputErrorOf([&] { KittiRawSequence seq(drive); });
  EXPECT_TRUE(contains(msg, calib.string())) << msg;
  EXPECT_TRUE(contains(msg, "key T has 2 values, expected 3")) << msg;
}

TEST(BadInput, MalformedCalibrationLine) {
  TempDir tmp;
  writeText(tmp / "calib.txt", "P0: 1 2 3\nthis line has no key\n");
  const std::string msg = inputErrorOf([&] { readCalibFile(tmp / "calib.txt"); });
  EXPECT_TRUE(contains(msg, (tmp / "calib.txt").string()) && contains(msg, "line 2")) << msg;
  const CalibFile c = readCalibFile(rawDateDir() / "calib_cam_to_cam.txt");
  EXPECT_TRUE(contains(inputErrorOf([&] { c.get("P_rect_09", 12); }), "missing key P_rect_09"));
  EXPECT_TRUE(contains(inputErrorOf([&] { c.get("calib_time", 1); }), "is not numeric"));
}

TEST(BadInput, NonFinitePoints) {
  TempDir tmp;
  const fs::path bin = copyOfFrame(tmp);
  for (float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::fstream f(bin, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(7 * 16 + 4);  // y of point 7
    f.write(reinterpret_cast<const char*>(&bad), sizeof(bad));
    f.close();
    const std::string msg = inputErrorOf([&] { readKittiBin(bin); });
    EXPECT_TRUE(contains(msg, bin.string())) << msg;
    EXPECT_TRUE(contains(msg, "non-finite point at index 7")) << msg;
  }
}

TEST(BadInput, EmptyFrame) {
  TempDir tmp;
  writeText(tmp / "000000.bin", "");
  const std::string msg = inputErrorOf([&] { readKittiBin(tmp / "000000.bin"); });
  EXPECT_TRUE(contains(msg, (tmp / "000000.bin").string())) << msg;
  EXPECT_TRUE(contains(msg, "empty scan: 0 points")) << msg;
}

TEST(BadInput, MissingScanFile) {
  TempDir tmp;
  const std::string msg = inputErrorOf([&] { readKittiBin(tmp / "nope.bin"); });
  EXPECT_TRUE(contains(msg, (tmp / "nope.bin").string()) && contains(msg, "cannot open")) << msg;
}

TEST(BadInput, NonMonotonicTimestamps) {
  TempDir tmp;
  const fs::path drive = rawFixture(tmp, true);
  const fs::path ts = drive / "velodyne_points/timestamps.txt";
  std::vector<std::string> lines = readLines(ts);
  std::swap(lines[2], lines[3]);  // line 4 now goes back in time
  fs::remove(ts);
  writeLines(ts, lines);
  const std::string msg = inputErrorOf([&] { KittiRawSequence seq(drive); });
  EXPECT_TRUE(contains(msg, ts.string())) << msg;
  EXPECT_TRUE(contains(msg, "timestamp at line 4 goes backwards")) << msg;
}

TEST(BadInput, TimestampCountDoesNotMatchScans) {
  TempDir tmp;
  const fs::path drive = rawFixture(tmp, true);
  const fs::path ts = drive / "velodyne_points/timestamps_end.txt";
  std::vector<std::string> lines = readLines(ts);
  lines.pop_back();
  fs::remove(ts);
  writeLines(ts, lines);
  const std::string msg = inputErrorOf([&] { KittiRawSequence seq(drive); });
  EXPECT_TRUE(contains(msg, ts.string())) << msg;
  EXPECT_TRUE(contains(msg, "has 39 timestamps but velodyne_points/data has 40 scans")) << msg;
}

TEST(BadInput, MalformedPoseLine) {
  TempDir tmp;
  writeText(tmp / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
  const std::string msg = inputErrorOf([&] { readKittiPoses(tmp / "poses.txt"); });
  EXPECT_TRUE(contains(msg, (tmp / "poses.txt").string()) && contains(msg, "line 2")) << msg;
}

TEST(BadInput, OdometryPoseCountDoesNotMatchScans) {
  TempDir tmp;
  const fs::path seq_dir = tmp / "00";
  fs::create_directories(seq_dir);
  fs::create_directory_symlink(semanticKittiSeq() / "velodyne", seq_dir / "velodyne");
  copyWritable(semanticKittiSeq() / "calib.txt", seq_dir / "calib.txt");
  copyWritable(semanticKittiSeq() / "times.txt", seq_dir / "times.txt");
  std::vector<std::string> poses = readLines(semanticKittiSeq() / "poses.txt");
  poses.pop_back();
  writeLines(seq_dir / "poses.txt", poses);
  const std::string msg = inputErrorOf([&] { KittiOdometrySequence seq(seq_dir); });
  EXPECT_TRUE(contains(msg, (seq_dir / "poses.txt").string())) << msg;
  EXPECT_TRUE(contains(msg, "has 2 poses but velodyne has 3 scans")) << msg;
  fs::remove(seq_dir / "poses.txt");  // absent poses are fine: no reference trajectory
  EXPECT_FALSE(KittiOdometrySequence(seq_dir).referencePoses().has_value());
}

TEST(BadInput, OxtsRecordWithTooFewValues) {
  TempDir tmp;
  writeText(tmp / "0000000000.txt", "49.0 8.4 114.0\n");
  const std::string msg = inputErrorOf([&] { readOxtsFile(tmp / "0000000000.txt"); });
  EXPECT_TRUE(contains(msg, (tmp / "0000000000.txt").string())) << msg;
  EXPECT_TRUE(contains(msg, "has 3 values, expected 30")) << msg;
}

TEST(BadInput, DepthPngThatIsNot16Bit) {
  TempDir tmp;
  writeRgbPng(tmp / "rgb.png", cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::string msg = inputErrorOf([&] { readDepthPng(tmp / "rgb.png"); });
  EXPECT_TRUE(contains(msg, (tmp / "rgb.png").string())) << msg;
  EXPECT_TRUE(contains(msg, "not a 16-bit single-channel PNG")) << msg;
  writeText(tmp / "junk.png", "not a png");
  EXPECT_TRUE(contains(inputErrorOf([&] { readColorImage(tmp / "junk.png"); }), "not a PNG file"));
  EXPECT_TRUE(contains(msg, "(8-bit RGB)")) << msg;
}

}  // namespace
}  // namespace unilips::io
