// Box files: per-frame text (the simulator's ground truth and our predictions) and nuScenes
// results JSON; round trips, the simulator's exact format and one test per bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io_test_util.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/io/boxes_file.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;
namespace label = core::label;

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

core::Box3 makeBox(uint16_t cls, double x, double yaw, bool moving, int track, double score) {
  core::Box3 b;
  b.centre = Eigen::Vector3d(x, -2.25, 0.8125);
  b.size_lwh = Eigen::Vector3d(4.5, 1.875, 1.5);
  b.yaw = yaw;
  b.velocity_xy = Eigen::Vector2d(3.1, -0.7);
  b.label = cls;
  b.track_id = track;
  b.score = score;
  b.num_points = 123;
  b.moving = moving;
  return b;
}

// The simulator's header (sim/ground_truth.cpp formatBoxes) and one of its lines.
const std::string kSimHeader =
    "# track_id class moving x y z length width height yaw vx vy vz num_points"
    "  (LiDAR frame at the frame time; m, rad, m/s)\n";

TEST(BoxesFileText, ReadsTheSimulatorFormat) {
  TempDir tmp;
  const fs::path p = tmp / "000000.txt";
  writeText(p, kSimHeader +
                   "3 car 1 12.3456 -4.5000 -0.9000 4.200 1.800 1.500 0.12345 5.000 0.250 "
                   "0.000 87\n"
                   "-1 person 0 7.0000 2.0000 -0.8000 0.600 0.600 1.750 -3.00000 0.000 0.000 "
                   "0.000 0\n");
  const std::vector<core::Box3> b = readFrameBoxes(p);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].track_id, 3);
  EXPECT_EQ(b[0].label, label::kCar);
  EXPECT_TRUE(b[0].moving);
  EXPECT_NEAR(b[0].centre.x(), 12.3456, 1e-12);
  EXPECT_NEAR(b[0].centre.y(), -4.5, 1e-12);
  EXPECT_NEAR(b[0].centre.z(), -0.9, 1e-12);
  EXPECT_NEAR(b[0].size_lwh.x(), 4.2, 1e-12);
  EXPECT_NEAR(b[0].size_lwh.y(), 1.8, 1e-12);
  EXPECT_NEAR(b[0].size_lwh.z(), 1.5, 1e-12);
  EXPECT_NEAR(b[0].yaw, 0.12345, 1e-12);
  EXPECT_NEAR(b[0].velocity_xy.x(), 5.0, 1e-12);
  EXPECT_NEAR(b[0].velocity_xy.y(), 0.25, 1e-12);
  EXPECT_EQ(b[0].num_points, 87);
  EXPECT_EQ(b[0].score, 1.0);  // ground truth has no score column
  EXPECT_EQ(b[1].track_id, -1);
  EXPECT_EQ(b[1].label, label::kPerson);
  EXPECT_FALSE(b[1].moving);
  EXPECT_NEAR(b[1].yaw, -3.0, 1e-12);
  EXPECT_EQ(b[1].num_points, 0);
}

TEST(BoxesFileText, MovingClassNameReadsAsStaticClassAndMoving) {
  TempDir tmp;
  const fs::path p = tmp / "f.txt";
  writeText(p, "1 moving-car 0 1 2 3 4 2 1.5 0 0 0 0 5 0.5\n");
  const std::vector<core::Box3> b = readFrameBoxes(p);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].label, label::kCar);
  EXPECT_TRUE(b[0].moving);
  EXPECT_EQ(b[0].score, 0.5);
}

TEST(BoxesFileText, RoundTripIsExact) {
  TempDir tmp;
  const fs::path p = tmp / "sub" / "000042.txt";
  const std::vector<core::Box3> in = {makeBox(label::kCar, 10.123456789, 0.3, true, 7, 0.91),
                                      makeBox(label::kBicyclist, -3.5, -2.9, false, -1, 0.1)};
  writeFrameBoxes(p, in);
  std::ifstream f(p);
  std::string first;
  std::getline(f, first);
  EXPECT_EQ(first.rfind("# track_id class moving", 0), 0u) << first;
  const std::vector<core::Box3> out = readFrameBoxes(p);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].centre, in[i].centre);
    EXPECT_EQ(out[i].size_lwh, in[i].size_lwh);
    EXPECT_EQ(out[i].yaw, in[i].yaw);
    EXPECT_EQ(out[i].velocity_xy, in[i].velocity_xy);
    EXPECT_EQ(out[i].label, in[i].label);
    EXPECT_EQ(out[i].track_id, in[i].track_id);
    EXPECT_EQ(out[i].score, in[i].score);
    EXPECT_EQ(out[i].num_points, in[i].num_points);
    EXPECT_EQ(out[i].moving, in[i].moving);
  }
  EXPECT_EQ(listTree(tmp.path()), (std::vector<std::string>{"sub", "sub/000042.txt"}));
}

TEST(BoxesFileText, EmptyListWritesHeaderOnly) {
  TempDir tmp;
  writeFrameBoxes(tmp / "e.txt", {});
  EXPECT_TRUE(readFrameBoxes(tmp / "e.txt").empty());
}

// ---- bad text input: each names the file (and the line) ----
std::string textError(const std::string& body) {
  TempDir tmp;
  const fs::path p = tmp / "bad.txt";
  writeText(p, kSimHeader + body);
  const std::string msg = inputErrorOf([&] { readFrameBoxes(p); });
  EXPECT_TRUE(contains(msg, "bad.txt")) << msg;
  return msg;
}

TEST(BoxesFileTextBadInput, MissingFile) {
  TempDir tmp;
  const std::string msg = inputErrorOf([&] { readFrameBoxes(tmp / "none.txt"); });
  EXPECT_TRUE(contains(msg, "none.txt")) << msg;
}

TEST(BoxesFileTextBadInput, WrongColumnCount) {
  const std::string msg = textError("1 car 0 1 2 3 4 2 1.5 0 0 0 0\n");
  EXPECT_TRUE(contains(msg, "line 2")) << msg;
  EXPECT_TRUE(contains(msg, "got 13")) << msg;
  EXPECT_TRUE(contains(textError("1 car 0 1 2 3 4 2 1.5 0 0 0 0 5 0.5 9\n"), "got 16"));
}

TEST(BoxesFileTextBadInput, MalformedNumber) {
  const std::string msg = textError("1 car 0 1 2 abc 4 2 1.5 0 0 0 0 5\n");
  EXPECT_TRUE(contains(msg, "line 2")) << msg;
  EXPECT_TRUE(contains(msg, "abc")) << msg;
  EXPECT_TRUE(contains(textError("1.5 car 0 1 2 3 4 2 1.5 0 0 0 0 5\n"), "track_id"));
  EXPECT_TRUE(contains(textError("1 car 0 1 2 3 4 2 1.5 0 0 0 0 5.5\n"), "num_points"));
  EXPECT_TRUE(contains(textError("1 car 0 1 2 3 4 2 1.5 0 0 0 0 -5\n"), "num_points"));
  EXPECT_TRUE(contains(textError("1 car 2 1 2 3 4 2 1.5 0 0 0 0 5\n"), "moving flag"));
  EXPECT_TRUE(contains(textError("1 car 0 1 2 3 -4 2 1.5 0 0 0 0 5\n"), "negative"));
}

TEST(BoxesFileTextBadInput, UnknownClass) {
  const std::string msg = textError("1 spaceship 0 1 2 3 4 2 1.5 0 0 0 0 5\n");
  EXPECT_TRUE(contains(msg, "line 2")) << msg;
  EXPECT_TRUE(contains(msg, "unknown class \"spaceship\"")) << msg;
}

TEST(BoxesFileTextBadInput, NonFiniteNumber) {
  EXPECT_TRUE(contains(textError("1 car 0 nan 2 3 4 2 1.5 0 0 0 0 5\n"), "not a finite"));
  EXPECT_TRUE(contains(textError("1 car 0 1 2 3 4 2 1.5 inf 0 0 0 5\n"), "not a finite"));
  EXPECT_TRUE(contains(textError("1 car 0 1 2 3 4 2 1.5 0 0 0 0 5 nan\n"), "score"));
}

// ---- nuScenes JSON ----
TEST(BoxesFileJson, RoundTripWithYawQuaternionAndSizeOrder) {
  TempDir tmp;
  const fs::path p = tmp / "results.json";
  const std::vector<std::string> names = {"000000", "000001"};
  const std::vector<std::vector<core::Box3>> boxes = {
      {makeBox(label::kCar, 10, 0.3, true, 7, 0.9), makeBox(label::kPerson, 5, -2.5, false, 2, 0.4),
       makeBox(label::kBicyclist, 8, 3.0, true, 3, 0.7),
       makeBox(label::kMotorcycle, 9, 1.0, false, 4, 0.6)},
      {makeBox(label::kOtherVehicle, 20, 4.0, false, -1, 0.2),
       makeBox(label::kMovingTruck, 30, 0, false, 5, 0.3)}};
  writeNuscenesJson(p, names, boxes, "unilips test");
  const auto read = readNuscenesJson(p);
  ASSERT_EQ(read.size(), 2u);
  const std::vector<core::Box3>& f0 = read.at("000000");
  const std::vector<core::Box3>& f1 = read.at("000001");
  ASSERT_EQ(f0.size(), 4u);
  ASSERT_EQ(f1.size(), 2u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR((f0[i].centre - boxes[0][i].centre).norm(), 0, 1e-12);
    EXPECT_NEAR((f0[i].size_lwh - boxes[0][i].size_lwh).norm(), 0, 1e-12);  // w/l order undone
    EXPECT_NEAR(f0[i].yaw, boxes[0][i].yaw, 1e-12);                         // all in (-pi, pi]
    EXPECT_NEAR((f0[i].velocity_xy - boxes[0][i].velocity_xy).norm(), 0, 1e-12);
    EXPECT_EQ(f0[i].label, boxes[0][i].label);
    EXPECT_EQ(f0[i].moving, boxes[0][i].moving);
    EXPECT_EQ(f0[i].track_id, boxes[0][i].track_id);
    EXPECT_EQ(f0[i].score, boxes[0][i].score);
    EXPECT_EQ(f0[i].num_points, 0);  // not in the format
  }
  EXPECT_NEAR(f1[0].yaw, 4.0 - 2 * M_PI, 1e-12);  // same heading, wrapped
  EXPECT_EQ(f1[0].label, label::kOtherVehicle);
  EXPECT_EQ(f1[0].track_id, -1);
  EXPECT_EQ(f1[1].label, label::kTruck);  // moving-truck: truck with vehicle.moving
  EXPECT_TRUE(f1[1].moving);

  // The raw fields: nuScenes size order, quaternion, names, attributes.
  std::ifstream f(p);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(text, "\"use_lidar\": true")) << text.substr(0, 200);
  EXPECT_TRUE(contains(text, "\"use_camera\": false"));
  EXPECT_TRUE(contains(text, "\"description\": \"unilips test\""));
  EXPECT_TRUE(contains(text, "\"vehicle.moving\""));
  EXPECT_TRUE(contains(text, "\"pedestrian.standing\""));
  EXPECT_TRUE(contains(text, "\"cycle.with_rider\""));
  EXPECT_TRUE(contains(text, "\"cycle.without_rider\""));
  EXPECT_TRUE(contains(text, "\"vehicle.parked\""));
  EXPECT_TRUE(contains(text, "\"trailer\""));
  EXPECT_TRUE(contains(text, "\"tracking_id\": \"7\""));
}

TEST(BoxesFileJson, SizeIsWidthLengthHeightAndRotationIsWxyz) {
  TempDir tmp;
  const fs::path p = tmp / "r.json";
  core::Box3 b = makeBox(label::kCar, 1, M_PI / 2, false, 1, 0.5);
  b.size_lwh = Eigen::Vector3d(4, 2, 1.5);
  writeNuscenesJson(p, {"a"}, {{b}}, "");
  // Replace the box with one written by hand in nuScenes order: 90 degrees, w = 2, l = 4.
  writeText(p,
            "{\"results\": {\"a\": [{\"sample_token\": \"a\", \"translation\": [1, 2, 3], "
            "\"size\": [2, 4, 1.5], \"rotation\": [0.7071067811865476, 0, 0, "
            "0.7071067811865476], \"velocity\": [0, 0], \"detection_name\": \"car\", "
            "\"detection_score\": 0.5, \"attribute_name\": \"\"}]}}");
  const core::Box3 r = readNuscenesJson(p).at("a").at(0);
  EXPECT_NEAR(r.size_lwh.x(), 4, 1e-15);
  EXPECT_NEAR(r.size_lwh.y(), 2, 1e-15);
  EXPECT_NEAR(r.yaw, M_PI / 2, 1e-12);
  EXPECT_EQ(r.track_id, -1);
  EXPECT_FALSE(r.moving);
}

TEST(BoxesFileJson, WriterRejectsMismatchedSizesAndUnmappedClasses) {
  TempDir tmp;
  EXPECT_THROW(writeNuscenesJson(tmp / "a.json", {"a", "b"}, {{}}, ""), std::invalid_argument);
  EXPECT_THROW(writeNuscenesJson(tmp / "a.json", {"a"},
                                 {{makeBox(label::kBuilding, 1, 0, false, 1, 1)}}, ""),
               std::invalid_argument);
  EXPECT_THROW(writeNuscenesJson(tmp / "a.json", {"a", "a"}, {{}, {}}, ""), std::invalid_argument);
  EXPECT_FALSE(fs::exists(tmp / "a.json"));
}

// ---- bad JSON input ----
std::string jsonError(const std::string& text) {
  TempDir tmp;
  const fs::path p = tmp / "bad.json";
  writeText(p, text);
  const std::string msg = inputErrorOf([&] { readNuscenesJson(p); });
  EXPECT_TRUE(contains(msg, "bad.json")) << msg;
  return msg;
}

std::string oneBox(const std::string& replace_from, const std::string& replace_to) {
  std::string box =
      "{\"sample_token\": \"a\", \"translation\": [1, 2, 3], \"size\": [2, 4, 1.5], "
      "\"rotation\": [1, 0, 0, 0], \"velocity\": [0, 0], \"detection_name\": \"car\", "
      "\"detection_score\": 0.5, \"attribute_name\": \"vehicle.moving\"}";
  if (!replace_from.empty()) box.replace(box.find(replace_from), replace_from.size(), replace_to);
  return "{\"results\": {\"a\": [" + box + "]}}";
}

TEST(BoxesFileJsonBadInput, MissingFile) {
  TempDir tmp;
  const std::string msg = inputErrorOf([&] { readNuscenesJson(tmp / "none.json"); });
  EXPECT_TRUE(contains(msg, "none.json")) << msg;
}

TEST(BoxesFileJsonBadInput, MalformedJson) {
  const std::string msg = jsonError("{\"results\": {\"a\": [\n{]}}");
  EXPECT_TRUE(contains(msg, "malformed JSON")) << msg;
  EXPECT_TRUE(contains(msg, "line 2")) << msg;
}

TEST(BoxesFileJsonBadInput, MissingResults) {
  EXPECT_TRUE(contains(jsonError("{\"meta\": {}}"), "no \"results\""));
  EXPECT_TRUE(contains(jsonError("{\"results\": {\"a\": 3}}"), "not an array"));
}

TEST(BoxesFileJsonBadInput, WellFormedBoxReads) {
  TempDir tmp;
  writeText(tmp / "ok.json", oneBox("", ""));
  EXPECT_EQ(readNuscenesJson(tmp / "ok.json").at("a").size(), 1u);
}

TEST(BoxesFileJsonBadInput, MissingOrWrongSizedField) {
  const std::string msg = jsonError(oneBox("\"size\": [2, 4, 1.5]", "\"size\": [2, 4]"));
  EXPECT_TRUE(contains(msg, "results[\"a\"][0]")) << msg;
  EXPECT_TRUE(contains(msg, "\"size\"")) << msg;
  EXPECT_TRUE(contains(jsonError(oneBox("\"velocity\": [0, 0], ", "")), "\"velocity\""));
  EXPECT_TRUE(contains(jsonError(oneBox("\"detection_score\": 0.5", "\"detection_score\": \"x\"")),
                       "detection_score"));
}

TEST(BoxesFileJsonBadInput, NonFiniteNumber) {
  const std::string msg =
      jsonError(oneBox("\"translation\": [1, 2, 3]", "\"translation\": [1, 1e999, 3]"));
  EXPECT_TRUE(contains(msg, "overflow")) << msg;  // the parser rejects it as malformed
}

TEST(BoxesFileJsonBadInput, UnknownClass) {
  const std::string msg =
      jsonError(oneBox("\"detection_name\": \"car\"", "\"detection_name\": \"traffic_cone\""));
  EXPECT_TRUE(contains(msg, "unknown detection_name \"traffic_cone\"")) << msg;
}

}  // namespace
}  // namespace unilips::io
