#include "unilips/sim/simulator.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/io/atomic_file.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/poses_file.hpp"
#include "unilips/io/timestamps.hpp"
#include "unilips/sim/camera_render.hpp"
#include "unilips/sim/ground_truth.hpp"
#include "unilips/sim/kitti_writer.hpp"
#include "unilips/sim/random.hpp"
#include "unilips/sim/raycaster.hpp"

namespace unilips::sim {
namespace fs = std::filesystem;
namespace {

constexpr double kEpoch = 1767268800.0;  // 2026-01-01 12:00:00 UTC: the log clock's zero

std::string frameName(int i) {
  return fmt::format("{:010d}", i);
}

std::string simYaml(const SimConfig& c) {
  return fmt::format(
      "# unilips simulate: the configuration that produced this folder\n"
      "scene: {}\nseed: {}\nframes: {}\nlidar: {}\nloop: {}\nego_speed_m_s: {}\n"
      "traffic_density: {}\ncamera: {}\ncamera_lag_s: {}\ncalib_error_deg: {}\n"
      "calib_error_m: {}\nsegmenter_strength: {}\n",
      c.world.scene == SceneKind::kUrban ? "urban" : "highway", c.world.seed, c.frames, c.lidar,
      c.world.loop, c.world.ego_speed_m_s, c.world.traffic_density, c.camera, c.camera_lag_s,
      c.calib_error_deg, c.calib_error_m, c.segmenter.strength);
}

}  // namespace

World worldFor(const SimConfig& config) {
  const LidarConfig lidar = lidarPreset(config.lidar);
  WorldConfig wc = config.world;
  wc.duration_s = config.frames / lidar.rate_hz + 0.5;
  wc.roi_m = lidar.max_range_m + 30;
  return makeWorld(wc);
}

SimSummary simulate(const SimConfig& config, const fs::path& out_arg, const Progress& progress) {
  const fs::path out = io::folderPath(out_arg);
  const auto wall0 = std::chrono::steady_clock::now();
  if (config.frames <= 0) throw std::invalid_argument("frames must be positive");
  if (fs::exists(out) && !config.overwrite)
    throw std::runtime_error(out.string() + ": already exists (pass --overwrite to replace it)");
  // Overwriting only ever replaces an earlier simulator output (or an empty folder).
  if (fs::exists(out) && !fs::exists(out / "sim.yaml") && !fs::is_empty(out))
    throw std::runtime_error(out.string() +
                             ": exists and is not a simulator output; refusing to replace it");
  const fs::path tmp = io::partialPath(out);
  fs::remove_all(tmp);
  fs::create_directories(tmp);

  const LidarConfig lidar = lidarPreset(config.lidar);
  const World world = worldFor(config);
  RayCaster caster(world);
  const Eigen::Isometry3d T_velo_imu = rigTveloImu();
  const Eigen::Isometry3d T_body_lidar = T_velo_imu.inverse();
  const core::Camera camera = rigCamera();
  const core::Camera camera_true =
      perturbedCamera(camera, config.world.seed, config.calib_error_deg, config.calib_error_m);
  const double period = 1.0 / lidar.rate_hz;

  SimSummary summary;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> t_frame, t_start, t_end, t_image;
  Eigen::Isometry3d T_world_lidar0 = Eigen::Isometry3d::Identity();
  std::size_t total_points = 0;
  for (int i = 0; i < config.frames; ++i) {
    const std::string name = frameName(i);
    const double ts = i * period;
    const Sweep sweep = simulateSweep(world, caster, lidar, T_body_lidar, ts,
                                      mix64(config.world.seed) ^ static_cast<uint64_t>(i));
    if (sweep.cloud.empty())
      throw std::runtime_error(fmt::format("frame {}: the LiDAR saw nothing", i));
    io::writeKittiBin(tmp / "velodyne_points" / "data" / (name + ".bin"), sweep.cloud);
    io::writeLabels(tmp / "gt" / "labels" / (name + ".label"), sweep.labels);
    total_points += sweep.cloud.size();

    const double tf = ts + 0.5 * period;  // the LiDAR faces forward
    const Eigen::Isometry3d T_world_lidar = world.ego.pose(tf) * T_body_lidar;
    if (i == 0) T_world_lidar0 = T_world_lidar;
    poses.push_back(T_world_lidar0.inverse() * T_world_lidar);
    t_frame.push_back(kEpoch + tf);
    t_start.push_back(kEpoch + ts);
    t_end.push_back(kEpoch + ts + period);

    std::vector<GtBox> boxes = boxesAt(world, T_world_lidar, tf, lidar.max_range_m);
    for (GtBox& b : boxes)
      for (uint32_t w : sweep.labels)
        if (core::instanceOf(w) == b.track_id && core::isMovable(core::semanticOf(w)))
          ++b.num_points;
    io::writeTextAtomic(tmp / "gt" / "boxes" / (name + ".txt"), formatBoxes(boxes));

    if (config.camera) {
      const double tc = tf + config.camera_lag_s;
      caster.setTime(tc);
      const Eigen::Isometry3d T_world_cam =
          world.ego.pose(tc) * T_body_lidar * camera_true.T_cam_lidar.inverse();
      const CameraImages img = renderCamera(caster, camera_true, T_world_cam, lidar.max_range_m);
      io::writeRgbPng(tmp / "image_02" / "data" / (name + ".png"), img.rgb);
      io::writeLabelPng(tmp / "gt" / "label_image_02" / (name + ".png"), img.labels);
      io::writeLabelPng(tmp / "gt" / "instance_image_02" / (name + ".png"), img.instances);
      io::writeDepthPng(tmp / "gt" / "depth_image_02" / (name + ".png"), img.depth);
      const cv::Mat seg = simulateSegmenter(img.labels, img.instances, config.segmenter,
                                            mix64(config.world.seed * 31 + i));
      io::writeLabelPng(tmp / "seg2d" / "image_02" / (name + ".png"), seg);
      t_image.push_back(kEpoch + tc);
    }
    if (progress) progress(i + 1, config.frames);
  }
  io::writeTimestamps(tmp / "velodyne_points" / "timestamps.txt", t_frame);
  io::writeTimestamps(tmp / "velodyne_points" / "timestamps_start.txt", t_start);
  io::writeTimestamps(tmp / "velodyne_points" / "timestamps_end.txt", t_end);
  if (config.camera) io::writeTimestamps(tmp / "image_02" / "timestamps.txt", t_image);
  io::writeKittiPoses(tmp / "gt" / "poses.txt", poses);
  writeKittiCalib(tmp, camera, T_velo_imu);
  const double t_last = config.frames * period;
  writeOxts(tmp / "oxts", world.ego,
            simulateImu(world.ego, 0.0, t_last, config.imu, config.world.seed), kEpoch);
  io::writeTextAtomic(tmp / "sim.yaml", simYaml(config));

  if (fs::exists(out)) fs::remove_all(out);
  fs::rename(tmp, out);

  summary.frames = config.frames;
  summary.mean_points_per_scan = static_cast<double>(total_points) / config.frames;
  for (std::size_t i = 1; i < poses.size(); ++i)
    summary.path_length_m += (poses[i].translation() - poses[i - 1].translation()).norm();
  summary.duration_s = t_last;
  summary.static_triangles = world.static_mesh.numTriangles();
  for (const Actor& a : world.actors)
    (a.moving ? summary.moving_actors : summary.parked_vehicles)++;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return summary;
}

}  // namespace unilips::sim
