// The tracked objects of the dense frames: each track's accumulated points in its box frame,
// thinned to one per voxel, and placed at a frame by its box then, without the frame's own.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <random>

#include "unilips/pipeline/object_clouds.hpp"

using namespace unilips;
using pipeline::ObjectCloud;

namespace {

// A box of 4 x 2 x 1.5 m moving along +x at 1 m per frame, seen from a sensor standing at the
// origin; its surface points are the same in the box frame every frame.
struct MovingBox {
  static constexpr int kFrames = 6;
  std::vector<Eigen::Vector3f> surface_box;  // box frame, m
  std::vector<core::ScanPoints> scans;
  std::vector<std::vector<uint8_t>> moving;
  std::vector<Eigen::Isometry3d> poses =
      std::vector<Eigen::Isometry3d>(kFrames, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1.7)));
  boxes::Track track;

  MovingBox() {
    // Half a 3 cm voxel from every voxel face: rounding cannot move a copy to another voxel.
    for (int i = 0; i < 14; ++i)
      for (int j = 0; j < 5; ++j)
        surface_box.emplace_back(-1.985f + 0.3f * i, -0.985f, -0.685f + 0.3f * j);
    track.label = 10;
    for (int f = 0; f < kFrames; ++f) {
      boxes::TrackState s;
      s.frame = f;
      s.measured = f != 3;  // frame 3: a prediction, its points not collected
      s.box.centre = {10.0 + f, 5.0, 0.75};
      s.box.size_lwh = {4, 2, 1.5};
      track.states.push_back(s);
      core::ScanPoints scan;
      std::vector<uint8_t> flags;
      for (const Eigen::Vector3f& p : surface_box) {
        scan.push_back((p.cast<double>() + s.box.centre - poses[f].translation()).cast<float>());
        flags.push_back(1);
      }
      scan.emplace_back(30.f, 0.f, 0.f), flags.push_back(1);       // moving, outside the box
      scan.emplace_back(10.f + f, 5.f, -1.f), flags.push_back(0);  // static, inside it
      scans.push_back(scan);
      moving.push_back(flags);
    }
  }
};

}  // namespace

// Against a std::map of the voxels met in frame order: the first point of each voxel stays
// with its frame, and a frame left without points loses its run.
TEST(ObjectClouds, ThinningKeepsTheFirstPointOfEachVoxelWithItsFrame) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  ObjectCloud cloud;
  for (int frame : {2, 3, 7, 8}) {
    cloud.runs.emplace_back(frame, cloud.points.size());
    for (int k = 0; k < (frame == 8 ? 1 : 400); ++k)
      cloud.points.emplace_back(u(rng), u(rng), u(rng));
  }
  cloud.points.back() = cloud.points.front();  // frame 8: a copy of frame 2's first point
  const double voxel_m = 0.1;
  std::map<std::array<int, 3>, int> seen;
  std::vector<std::pair<Eigen::Vector3f, int>> expected;  // point, frame
  for (std::size_t r = 0; r < cloud.runs.size(); ++r) {
    const std::size_t end =
        r + 1 < cloud.runs.size() ? cloud.runs[r + 1].second : cloud.points.size();
    for (std::size_t k = cloud.runs[r].second; k < end; ++k) {
      const Eigen::Vector3f& p = cloud.points[k];
      const std::array<int, 3> v = {static_cast<int>(std::floor(p.x() / voxel_m)),
                                    static_cast<int>(std::floor(p.y() / voxel_m)),
                                    static_cast<int>(std::floor(p.z() / voxel_m))};
      if (seen.emplace(v, 1).second) expected.emplace_back(p, cloud.runs[r].first);
    }
  }
  const ObjectCloud thin = pipeline::thinObjectCloud(cloud, voxel_m);
  ASSERT_EQ(thin.points.size(), expected.size());
  EXPECT_LT(thin.points.size(), cloud.points.size());
  ASSERT_EQ(thin.runs.size(), 3u);  // frame 8's only point was a copy
  for (std::size_t r = 0; r < thin.runs.size(); ++r) {
    const std::size_t end = r + 1 < thin.runs.size() ? thin.runs[r + 1].second : thin.points.size();
    EXPECT_LT(thin.runs[r].second, end);
    for (std::size_t k = thin.runs[r].second; k < end; ++k) {
      EXPECT_EQ(thin.points[k], expected[k].first) << k;
      EXPECT_EQ(thin.runs[r].first, expected[k].second) << k;
    }
  }
}

// A box that returns the same surface every frame: without thinning its cloud holds every
// measured frame's copy, with it one copy (the first frame's); points outside the box (grown by
// the margin) and static points are never taken.
TEST(ObjectClouds, ASurfaceSeenEveryFrameIsKeptOnce) {
  const MovingBox drive;
  const core::BorrowedScans scans(drive.scans);
  const pipeline::ScanValues<uint8_t> moving(drive.moving);
  const auto every =
      pipeline::objectClouds(scans, drive.poses, moving, {drive.track}, 0.2, 0.0).at(0);
  const std::size_t n = drive.surface_box.size();
  ASSERT_EQ(every.points.size(), 5 * n);  // frames 0, 1, 2, 4, 5
  ASSERT_EQ(every.runs.size(), 5u);
  for (std::size_t k = 0; k < every.points.size(); ++k)
    EXPECT_LT((every.points[k] - drive.surface_box[k % n]).norm(), 1e-4f) << k;
  const auto thin =
      pipeline::objectClouds(scans, drive.poses, moving, {drive.track}, 0.2, 0.03).at(0);
  ASSERT_EQ(thin.points.size(), n);
  ASSERT_EQ(thin.runs.size(), 1u);
  EXPECT_EQ(thin.runs[0], std::make_pair(0, std::size_t{0}));
}

// Placed at frame i: the box pose then, in the sensor frame, and the points of every other
// frame; the frame's own points are left to the raw scan.
TEST(ObjectClouds, PlacedAtAFrameWithoutItsOwnPoints) {
  const MovingBox drive;
  const core::BorrowedScans scans(drive.scans);
  const pipeline::ScanValues<uint8_t> moving(drive.moving);
  const std::vector<boxes::Track> tracks = {drive.track};
  const auto every = pipeline::objectClouds(scans, drive.poses, moving, tracks, 0.2, 0.0);
  const std::size_t n = drive.surface_box.size();
  for (int i : {0, 3, 5}) {
    const auto placed = pipeline::placedObjects(tracks, every, drive.poses[i], i);
    ASSERT_EQ(placed.size(), 1u) << i;
    const densify::PlacedObject& o = placed[0];
    EXPECT_EQ(o.label, 10);
    std::size_t count = 0;
    for (const auto& part : o.points_shared) {
      count += part.size();
      for (const Eigen::Vector3f& p : part) {  // lands on the scan of frame i, to 0.1 mm
        const Eigen::Vector3d q = o.T_sensor_object * p.cast<double>();
        const std::size_t k = static_cast<std::size_t>(&p - every[0].points.data()) % n;
        EXPECT_LT((q.cast<float>() - drive.scans[i][k]).norm(), 1e-4f);
      }
    }
    EXPECT_EQ(count, (i == 3 ? 5 : 4) * n) << i;  // frame 3 was not measured: nothing of its own
  }
  // Thinned to frame 0's copy: frame 0 has nothing more to add and places no object.
  const auto thin = pipeline::objectClouds(scans, drive.poses, moving, tracks, 0.2, 0.03);
  EXPECT_TRUE(pipeline::placedObjects(tracks, thin, drive.poses[0], 0).empty());
  EXPECT_EQ(
      pipeline::placedObjects(tracks, thin, drive.poses[2], 2).at(0).points_shared.at(0).size(), n);
}
