// KittiRawSequence on the 40 real frames of KITTI raw drive 0013, and on a synthetic fixture
// whose OXTS stream runs at 100 Hz (as the simulator writes it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "io_test_util.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/io/kitti_raw.hpp"
#include "unilips/io/oxts.hpp"
#include "unilips/io/timestamps.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;

const KittiRawSequence& drive() {
  static const KittiRawSequence seq(rawDrive());
  return seq;
}

TEST(KittiRaw, FortyFramesWithPlausiblePointCounts) {
  const KittiRawSequence& seq = drive();
  ASSERT_EQ(seq.numFrames(), 40u);
  EXPECT_EQ(seq.format(), "kitti_raw");
  EXPECT_EQ(seq.frameName(0), "0000000000");
  EXPECT_EQ(seq.frameName(39), "0000000039");
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    const core::PointCloud cloud = seq.scan(i);
    EXPECT_GE(cloud.size(), 100000u) << "frame " << i;
    EXPECT_LE(cloud.size(), 130000u) << "frame " << i;
    ASSERT_TRUE(cloud.hasTime());
    ASSERT_EQ(cloud.intensity.size(), cloud.size());
  }
}

TEST(KittiRaw, LeftColourImageHasKittiSize) {
  const KittiRawSequence& seq = drive();
  ASSERT_EQ(seq.cameras().size(), 1u);  // only image_02 is in the sample
  const core::Camera& cam = seq.cameras()[0];
  EXPECT_EQ(cam.name, "image_02");
  EXPECT_EQ(cam.width, 1242);
  EXPECT_EQ(cam.height, 375);
  const cv::Mat img = seq.image(0, 5);
  EXPECT_EQ(img.cols, 1242);
  EXPECT_EQ(img.rows, 375);
  EXPECT_EQ(img.type(), CV_8UC3);
}

TEST(KittiRaw, TimestampStreamsAreMonotonicAndFrameTimeIsMidSweep) {
  const KittiRawSequence& seq = drive();
  for (std::size_t i = 1; i < seq.numFrames(); ++i) {
    const double dt = seq.frameTime(i) - seq.frameTime(i - 1);
    EXPECT_GT(dt, 0.09) << i;  // 10 Hz
    EXPECT_LT(dt, 0.11) << i;
  }
  const std::vector<double>& cam_t = seq.imageTimes(0);
  ASSERT_EQ(cam_t.size(), 40u);
  for (std::size_t i = 1; i < cam_t.size(); ++i) EXPECT_GT(cam_t[i], cam_t[i - 1]);
  // Through the Sequence interface; the camera fires when the scanner faces forward.
  const io::Sequence& as_sequence = seq;
  ASSERT_TRUE(as_sequence.imageTime(0, 7).has_value());
  EXPECT_EQ(*as_sequence.imageTime(0, 7), cam_t[7]);
  EXPECT_NEAR(*as_sequence.imageTime(0, 7), seq.frameTime(7), 0.02);  // 10.5 ms here
  EXPECT_FALSE(as_sequence.imageTime(0, 40).has_value());
  ASSERT_EQ(seq.oxtsTimes().size(), 40u);
  for (std::size_t i = 1; i < 40; ++i) EXPECT_GT(seq.oxtsTimes()[i], seq.oxtsTimes()[i - 1]);
  for (std::size_t i = 0; i < seq.numFrames(); ++i) {
    const auto sweep = seq.sweepTimes(i);
    ASSERT_TRUE(sweep.has_value());
    EXPECT_NEAR(sweep->second - sweep->first, 0.1035, 0.003) << i;
    // The scanner faces forward (camera trigger) at mid-sweep: timestamps.txt is the midpoint.
    EXPECT_NEAR(seq.frameTime(i), 0.5 * (sweep->first + sweep->second), 0.002) << i;
  }
}

TEST(KittiRaw, PointTimesFollowAzimuth) {
  const KittiRawSequence& seq = drive();
  const core::PointCloud cloud = seq.scan(0);
  const auto sweep = *seq.sweepTimes(0);
  const float duration = static_cast<float>(sweep.second - sweep.first);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    ASSERT_GE(cloud.time_s[i], 0.0f);
    ASSERT_LE(cloud.time_s[i], duration);
    const float az = std::atan2(p.y(), p.x());
    if (std::abs(az) < 0.01f) {
      EXPECT_NEAR(cloud.time_s[i], 0.5f * duration, 1e-3f);  // forward
    }
    if (std::abs(az - 1.5707963f) < 0.01f) {
      EXPECT_NEAR(cloud.time_s[i], 0.25f * duration, 1e-3f);  // left: before forward
    }
  }
}

// The vectorised times against the convention's formula in double precision: within 1e-6 s of
// a 0.1 s sweep for points all around (both sides of the +-180 deg seam, the axes, the sensor
// itself), and inside [0, duration].
TEST(KittiRaw, PointTimesMatchTheFormulaWithin1us) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-60.f, 60.f);
  core::PointCloud cloud;
  for (int i = 0; i < 20000; ++i) cloud.xyz.emplace_back(u(rng), u(rng), 0.1f * u(rng));
  for (const float s : {1.f, -1.f})
    cloud.xyz.insert(
        cloud.xyz.end(),
        {{-20.f, s * 1e-6f, 0.f}, {-20.f, s * 0.f, 0.f}, {s * 5.f, 0.f, 0.f}, {0.f, s * 5.f, 0.f}});
  cloud.xyz.emplace_back(0.f, 0.f, 0.f);
  const double duration = 0.1;
  sweepPointTimes(cloud, duration);
  ASSERT_EQ(cloud.time_s.size(), cloud.size());
  double worst = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    ASSERT_GE(cloud.time_s[i], 0.0f) << i;
    ASSERT_LE(cloud.time_s[i], static_cast<float>(duration)) << i;
    // At the seam (y = +-0 behind the sensor) both ends of the sweep are right.
    if (p.x() < 0.f && p.y() == 0.f) continue;
    const double want = (M_PI - std::atan2(double(p.y()), double(p.x()))) / (2 * M_PI) * duration;
    worst = std::max(worst, std::abs(cloud.time_s[i] - want));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(KittiRaw, ImuSamplesAreOxtsWithGravity) {
  const KittiRawSequence& seq = drive();
  ASSERT_EQ(seq.imu().size(), 40u);
  double mean_norm = 0;
  for (std::size_t k = 0; k < seq.imu().size(); ++k) {
    const core::ImuSample& s = seq.imu()[k];
    if (k > 0) {
      EXPECT_GT(s.t, seq.imu()[k - 1].t);
    }
    EXPECT_GT(s.accel_m_s2.z(), 9.0);  // gravity included
    mean_norm += s.accel_m_s2.norm() / double(seq.imu().size());
    EXPECT_LT(s.gyro_rad_s.norm(), 0.5);
  }
  EXPECT_NEAR(mean_norm, core::kGravity_m_s2, 0.3);
}

TEST(KittiRaw, ReferenceTrajectoryLengthAndSpeedMatchOxts) {
  const KittiRawSequence& seq = drive();
  const auto poses = seq.referencePoses();
  ASSERT_TRUE(poses.has_value());
  ASSERT_EQ(poses->size(), 40u);
  EXPECT_TRUE(poses->front().isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  double length = 0, max_rel_err = 0;
  for (std::size_t i = 1; i < poses->size(); ++i) {
    const double d = ((*poses)[i].translation() - (*poses)[i - 1].translation()).norm();
    length += d;
    const double v_pose = d / (seq.frameTime(i) - seq.frameTime(i - 1));
    const OxtsRecord& a = seq.oxtsRecords()[i - 1];
    const OxtsRecord& b = seq.oxtsRecords()[i];
    const double v_oxts =
        0.5 * (std::hypot(a.vf, a.vl) + std::hypot(b.vf, b.vl));  // m/s over ground
    EXPECT_NEAR(v_pose, v_oxts, 0.05 * v_oxts) << "frame " << i;
    max_rel_err = std::max(max_rel_err, std::abs(v_pose - v_oxts) / v_oxts);
  }
  EXPECT_GT(length, 40.0);
  EXPECT_LT(length, 50.0);
  // The car drives forward: the LiDAR x axis points along the motion.
  const Eigen::Vector3d last = poses->back().translation();
  EXPECT_GT(last.x(), 0.9 * last.norm());
  std::printf("[ info ] OXTS reference path: %.2f m over %zu frames, speed vs vf/vl: max %.2f %%\n",
              length, poses->size(), 100.0 * max_rel_err);
}

TEST(KittiRaw, RoadPointsProjectBelowTheHorizon) {
  const KittiRawSequence& seq = drive();
  const core::Camera& cam = seq.cameras()[0];
  // The horizon row: where a far point straight ahead at the sensor's height projects.
  const auto horizon = cam.project(Eigen::Vector3d(1000.0, 0.0, 0.0));
  ASSERT_TRUE(horizon.has_value());
  EXPECT_GT(horizon->v, 0.3 * cam.height);
  EXPECT_LT(horizon->v, 0.7 * cam.height);
  const core::PointCloud cloud = seq.scan(0);
  std::size_t road = 0, projected_road = 0, behind = 0;
  double min_road_v = 1e9;
  for (const Eigen::Vector3f& pf : cloud.xyz) {
    const Eigen::Vector3d p = pf.cast<double>();
    const auto px = cam.project(p);
    const double depth = (cam.T_cam_lidar * p).z();
    if (depth < 0) {
      ++behind;
      EXPECT_FALSE(px.has_value()) << "point behind the camera projected";
    }
    if (px) {
      EXPECT_GT(px->depth, 0.0);
      EXPECT_NEAR(px->depth, depth, 1e-2);  // P_rect_02 adds a 2.7 mm depth offset
    }
    const double range = p.head<2>().norm();
    if (p.z() < -1.4 && p.x() > 0 && range > 5 && range < 30) {
      // Inside the camera's horizontal field of view (+-40 deg) and far enough not to fall
      // below the image's bottom edge, a road point must be in the image.
      const bool in_view = std::abs(p.y()) < 0.7 * p.x() && range > 10;
      road += in_view;
      projected_road += in_view && px.has_value();
      if (px) {
        min_road_v = std::min(min_road_v, px->v);
        EXPECT_GT(px->v, horizon->v);
      }
    }
  }
  EXPECT_GT(behind, 10000u);
  EXPECT_GT(road, 1000u);
  EXPECT_GE(projected_road, road * 99 / 100);
  std::printf("[ info ] horizon row %.1f, %zu/%zu road points in view project, top row %.1f\n",
              horizon->v, projected_road, road, min_road_v);
}

TEST(KittiRaw, RealDriveHasNoLabels) {
  EXPECT_FALSE(drive().labels(0).has_value());
}

// A drive folder with the real scans and calibration but a synthetic 100 Hz OXTS stream of a
// car driving east at a constant 10 m/s: reference poses must follow it exactly.
TEST(KittiRaw, HundredHertzOxtsIsInterpolatedAtFrameTimes) {
  TempDir tmp;
  const fs::path drive_dir = tmp / "drive";
  fs::create_directories(drive_dir / "velodyne_points");
  fs::create_directory_symlink(rawDrive() / "velodyne_points" / "data",
                               drive_dir / "velodyne_points" / "data");
  for (const char* f : {"timestamps.txt", "timestamps_start.txt", "timestamps_end.txt"}) {
    fs::copy_file(rawDrive() / "velodyne_points" / f, drive_dir / "velodyne_points" / f);
  }
  fs::copy_file(rawDateDir() / "calib_imu_to_velo.txt", drive_dir / "calib_imu_to_velo.txt");
  const std::vector<double> frame_t = readTimestamps(drive_dir / "velodyne_points/timestamps.txt");
  const double t0 = frame_t.front() - 0.05, speed = 10.0, lat = 49.0, lon0 = 8.4;
  const double scale = std::cos(lat * std::numbers::pi / 180.0);
  std::vector<double> oxts_t;
  for (int k = 0; t0 + 0.01 * k < frame_t.back() + 0.05; ++k) {
    const double t = t0 + 0.01 * k;
    OxtsRecord r;
    r.lat = lat;
    r.lon = lon0 + speed * (t - t0) / (scale * 6378137.0) * 180.0 / std::numbers::pi;
    r.alt = 100;
    r.vf = speed;
    r.az = 9.81;
    char name[32];
    std::snprintf(name, sizeof(name), "%010d.txt", k);
    writeOxtsFile(drive_dir / "oxts" / "data" / name, r);
    oxts_t.push_back(t);
  }
  writeTimestamps(drive_dir / "oxts" / "timestamps.txt", oxts_t);

  const KittiRawSequence seq(drive_dir);
  EXPECT_TRUE(seq.cameras().empty());
  EXPECT_EQ(seq.imu().size(), oxts_t.size());
  EXPECT_GT(seq.imu().size(), 400u);
  const auto poses = seq.referencePoses();
  ASSERT_TRUE(poses.has_value());
  ASSERT_EQ(poses->size(), 40u);
  const Eigen::Matrix3d R_velo_imu = seq.T_velo_imu().rotation();
  for (std::size_t i = 0; i < poses->size(); ++i) {
    const Eigen::Vector3d expected =
        R_velo_imu * Eigen::Vector3d(speed * (seq.frameTime(i) - seq.frameTime(0)), 0, 0);
    // Timestamps parse to doubles with ~0.24 us resolution: 10 m/s * 1 us = 1e-5 m.
    EXPECT_LT(((*poses)[i].translation() - expected).norm(), 1e-4) << "frame " << i;
    EXPECT_LT(core::logSO3((*poses)[i].rotation()).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace unilips::io
