// Every writer round-trips through its reader, and writes are atomic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <opencv2/core.hpp>
#include <random>

#include "io_test_util.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/io/atomic_file.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/oxts.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/io/poses_file.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;

TEST(Writers, LabelsRoundTrip) {
  TempDir tmp;
  std::vector<uint32_t> labels;
  for (uint32_t i = 0; i < 1000; ++i) labels.push_back((i % 7) << 16 | (i % 260));
  writeLabels(tmp / "labels/000001.label", labels);
  EXPECT_EQ(fs::file_size(tmp / "labels/000001.label"), 4000u);
  EXPECT_EQ(readLabels(tmp / "labels/000001.label", 1000), labels);
}

TEST(Writers, KittiBinRoundTrip) {
  TempDir tmp;
  core::PointCloud cloud;
  for (int i = 0; i < 100; ++i) {
    cloud.push_back(Eigen::Vector3f(0.1f * i, -2.0f * i, 1e-3f * i), 0.01f * i, 0.0f);
  }
  writeKittiBin(tmp / "a.bin", cloud);
  EXPECT_EQ(fs::file_size(tmp / "a.bin"), 1600u);
  const core::PointCloud back = readKittiBin(tmp / "a.bin");
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_EQ(back.xyz, cloud.xyz);
  EXPECT_EQ(back.intensity, cloud.intensity);
  EXPECT_FALSE(back.hasTime());
}

TEST(Writers, KittiBinFromPointsAndIntensitiesAcrossChunks) {
  TempDir tmp;
  // More points than one chunk of the writer (4096), and not a whole number of chunks.
  std::vector<Eigen::Vector3f> xyz;
  std::vector<float> intensity;
  for (int i = 0; i < 10001; ++i) {
    xyz.emplace_back(0.5f * i, -1.25f * i, 3e-3f * i);
    intensity.push_back(static_cast<float>(i % 97) / 97.f);
  }
  writeKittiBin(tmp / "with.bin", xyz, intensity);
  EXPECT_EQ(fs::file_size(tmp / "with.bin"), 16u * 10001);
  const core::PointCloud with = readKittiBin(tmp / "with.bin");
  EXPECT_EQ(with.xyz, xyz);
  EXPECT_EQ(with.intensity, intensity);
  writeKittiBin(tmp / "without.bin", xyz, {});
  const core::PointCloud without = readKittiBin(tmp / "without.bin");
  EXPECT_EQ(without.xyz, xyz);
  EXPECT_EQ(without.intensity, std::vector<float>(xyz.size(), 0.f));
  intensity.pop_back();
  EXPECT_THROW(writeKittiBin(tmp / "bad.bin", xyz, intensity), std::invalid_argument);
  EXPECT_FALSE(fs::exists(tmp / "bad.bin"));
}

TEST(Writers, PosesRoundTripTo1e9) {
  TempDir tmp;
  std::vector<Eigen::Isometry3d> poses;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    poses.push_back(core::fromRollPitchYaw(
        u(rng), 0.5 * u(rng), 3.0 * u(rng),
        Eigen::Vector3d(1234.567890123 * u(rng), 98765.4321 * u(rng), 1e-7 * u(rng))));
  }
  writeKittiPoses(tmp / "poses/odometry.txt", poses);
  const std::vector<Eigen::Isometry3d> back = readKittiPoses(tmp / "poses/odometry.txt");
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_LT((back[i].matrix() - poses[i].matrix()).cwiseAbs().maxCoeff(), 1e-9) << i;
  }
}

TEST(Writers, PlyRoundTripAndFieldChecks) {
  TempDir tmp;
  std::vector<Eigen::Vector3f> xyz;
  PlyField label{"label", {}, {}}, prob{"static_probability", {}, {}};
  const int n = 100000;  // more than one block of the writer (2^15 vertices)
  for (int i = 0; i < n; ++i) {
    xyz.emplace_back(0.5f * i, -0.25f * i, 3.0f);
    label.u32.push_back(static_cast<uint32_t>(i * 9973u));
    prob.f32.push_back(float(i) / n);
  }
  writePly(tmp / "map/static.ply", xyz, {label, prob});
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100000\nproperty float x\n"
      "property float y\nproperty float z\nproperty uint label\n"
      "property float static_probability\nend_header\n";
  EXPECT_EQ(fs::file_size(tmp / "map/static.ply"), header.size() + 20u * n);
  const PlyData back = readPly(tmp / "map/static.ply");
  EXPECT_EQ(back.xyz, xyz);
  ASSERT_EQ(back.fields.size(), 2u);
  ASSERT_NE(back.field("label"), nullptr);
  EXPECT_EQ(back.field("label")->u32, label.u32);
  ASSERT_NE(back.field("static_probability"), nullptr);
  EXPECT_EQ(back.field("static_probability")->f32, prob.f32);
  EXPECT_EQ(back.field("missing"), nullptr);

  PlyField short_field{"label", {}, {1, 2, 3}};
  EXPECT_THROW(writePly(tmp / "bad.ply", xyz, {short_field}), std::invalid_argument);
  PlyField both{"x2", std::vector<float>(n, 1.0f), std::vector<uint32_t>(n, 1)};
  EXPECT_THROW(writePly(tmp / "bad.ply", xyz, {both}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(tmp / "bad.ply"));
}

// Rows filled one at a time (here every third point, its label converted on the way) give the
// file that writePly gives for the same points copied into columns, byte for byte.
TEST(Writers, PlyRowsEqualThePlyOfTheSameColumns) {
  TempDir tmp;
  const int n = 100000;  // more than one block of the writer (2^15 vertices)
  std::vector<Eigen::Vector3f> all;
  std::vector<uint16_t> labels16;
  std::vector<float> probability;
  for (int i = 0; i < n; ++i) {
    all.emplace_back(0.5f * i, -0.25f * i, 0.001f * i);
    labels16.push_back(static_cast<uint16_t>(i * 7919u));
    probability.push_back(float(i % 1000) / 999.f);
  }
  std::vector<Eigen::Vector3f> xyz;
  PlyField label{"label", {}, {}}, prob{"static_probability", {}, {}};
  for (int i = 0; i < n; i += 3) {
    xyz.push_back(all[i]);
    label.u32.push_back(labels16[i]);
    prob.f32.push_back(probability[i]);
  }
  writePly(tmp / "columns.ply", xyz, {label, prob});
  std::vector<std::size_t> asked;
  writePlyRows(tmp / "rows.ply", xyz.size(), {{"label", false}, {"static_probability", true}},
               [&](std::size_t i, uint32_t* v) {
                 asked.push_back(i);
                 const std::size_t k = 3 * i;
                 std::memcpy(v, all[k].data(), 12);
                 v[3] = labels16[k];
                 std::memcpy(v + 4, &probability[k], 4);
               });
  ASSERT_EQ(asked.size(), xyz.size());
  for (std::size_t i = 0; i < asked.size(); ++i) ASSERT_EQ(asked[i], i);  // in order, once each
  const auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(tmp / "rows.ply"), bytes(tmp / "columns.ply"));

  EXPECT_THROW(
      writePlyRows(tmp / "bad.ply", 3, {{"two words", true}}, [](std::size_t, uint32_t*) {}),
      std::invalid_argument);
  EXPECT_THROW(writePlyRows(tmp / "bad.ply", 3, {},
                            [](std::size_t i, uint32_t*) {
                              if (i == 2) throw std::runtime_error("row failed");
                            }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(tmp / "bad.ply"));  // nothing left looking complete
}

TEST(Writers, DepthPngQuantisesTo1Over256) {
  TempDir tmp;
  cv::Mat depth(37, 53, CV_32FC1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.3f, 250.0f);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) depth.at<float>(r, c) = u(rng);
  }
  depth.at<float>(0, 0) = 0.0f;
  depth.at<float>(0, 1) = -3.0f;
  depth.at<float>(0, 2) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(0, 3) = std::numeric_limits<float>::infinity();
  depth.at<float>(0, 4) = 1000.0f;  // beyond 65535 / 256 m: clamps
  writeDepthPng(tmp / "dense/depth_image_02/000000.png", depth);
  const cv::Mat back = readDepthPng(tmp / "dense/depth_image_02/000000.png");
  ASSERT_EQ(back.type(), CV_32FC1);
  ASSERT_EQ(back.size(), depth.size());
  for (int c = 0; c < 4; ++c) EXPECT_EQ(back.at<float>(0, c), 0.0f) << c;
  EXPECT_FLOAT_EQ(back.at<float>(0, 4), 65535.0f / 256.0f);
  double max_err = 0;
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = (r == 0 ? 5 : 0); c < depth.cols; ++c) {
      max_err = std::max(max_err, double(std::abs(back.at<float>(r, c) - depth.at<float>(r, c))));
    }
  }
  EXPECT_LE(max_err, 0.5 / 256.0 + 1e-5);
  EXPECT_GT(max_err, 0.0);  // it is quantised
}

TEST(Writers, LabelAndRgbPngRoundTrip) {
  TempDir tmp;
  cv::Mat labels(20, 30, CV_16UC1);
  cv::randu(labels, 0, 260);
  writeLabelPng(tmp / "seg2d/image_02/000000.png", labels);
  const cv::Mat back = readLabelPng(tmp / "seg2d/image_02/000000.png");
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(back != labels), 0);

  cv::Mat bgr(20, 30, CV_8UC3);
  cv::randu(bgr, 0, 256);
  writeRgbPng(tmp / "rgb.png", bgr);
  const cv::Mat rgb_back = readColorImage(tmp / "rgb.png");
  ASSERT_EQ(rgb_back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(rgb_back, bgr, cv::NORM_INF), 0.0);
  EXPECT_THROW(writeLabelPng(tmp / "x.png", bgr), std::invalid_argument);
  EXPECT_THROW(writeDepthPng(tmp / "x.png", labels), std::invalid_argument);
}

TEST(Writers, OxtsRoundTrip) {
  TempDir tmp;
  OxtsRecord r;
  r.lat = 49.013141872681;
  r.lon = 8.4378138518088;
  r.yaw = 1.8456953267949;
  r.az = 9.663174859472;
  r.wu = 0.006226415927148;
  r.navstat = 4;
  r.numsats = 8;
  r.orimode = 0;
  writeOxtsFile(tmp / "oxts/data/0000000000.txt", r);
  const OxtsRecord b = readOxtsFile(tmp / "oxts/data/0000000000.txt");
  EXPECT_EQ(b.lat, r.lat);
  EXPECT_EQ(b.lon, r.lon);
  EXPECT_EQ(b.yaw, r.yaw);
  EXPECT_EQ(b.az, r.az);
  EXPECT_EQ(b.wu, r.wu);
  EXPECT_EQ(b.navstat, 4);
  EXPECT_EQ(b.numsats, 8);
}

TEST(AtomicFile, LeavesNoTemporaryAndReplacesContent) {
  TempDir tmp;
  writeTextAtomic(tmp / "out/run.yaml", "first\n");
  writeTextAtomic(tmp / "out/run.yaml", "second\n");
  EXPECT_EQ(readFileBytes(tmp / "out/run.yaml"), "second\n");
  EXPECT_EQ(listTree(tmp.path()), (std::vector<std::string>{"out", "out/run.yaml"}));
}

TEST(AtomicFile, APieceWiseWriteAppearsOnlyWhenCommitted) {
  TempDir tmp;
  {
    AtomicFileWriter w(tmp / "state/a.bin");
    w.write("abc", 3);
    w.write("", 0);
    w.write("defg", 4);
    EXPECT_FALSE(fs::exists(tmp / "state/a.bin"));  // not before commit
    w.commit();
    EXPECT_THROW(w.write("x", 1), std::logic_error);
  }
  EXPECT_EQ(readFileBytes(tmp / "state/a.bin"), "abcdefg");
  {
    AtomicFileWriter w(tmp / "state/b.bin");  // destroyed uncommitted: nothing stays behind
    w.write("abc", 3);
  }
  EXPECT_EQ(listTree(tmp.path()), (std::vector<std::string>{"state", "state/a.bin"}));
}

TEST(AtomicFile, FailedWriteThrowsAndLeavesNothing) {
  TempDir tmp;
  // The parent "folder" is a regular file: the folder cannot be created (works even as root).
  writeTextAtomic(tmp / "blocker", "x");
  const fs::path target = tmp / "blocker" / "sub" / "000000.label";
  try {
    writeTextAtomic(target, "data");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), target.string())) << e.what();
  }
  // The target exists as a non-empty folder: the rename fails after the temp was written.
  fs::create_directories(tmp / "taken" / "inside");
  EXPECT_THROW(writeTextAtomic(tmp / "taken", "data"), std::runtime_error);
  EXPECT_EQ(listTree(tmp.path()), (std::vector<std::string>{"blocker", "taken", "taken/inside"}));
}

}  // namespace
}  // namespace unilips::io
