#pragma once
// `unilips simulate`: renders a sequence of the procedural world into a KITTI-raw-like drive
// folder plus exact ground truth, read back by the same code path as a real KITTI raw drive.
//
// OUT/ calib_cam_to_cam.txt calib_velo_to_cam.txt calib_imu_to_velo.txt sim.yaml
//      velodyne_points/{data/<frame>.bin, timestamps.txt, timestamps_start.txt, timestamps_end.txt}
//      image_02/{data/<frame>.png, timestamps.txt}
//      oxts/{data/<k>.txt, timestamps.txt, dataformat.txt}   100 Hz GPS/INS + IMU
//      seg2d/image_02/<frame>.png                            simulated 2D segmenter (16-bit ids)
//      gt/poses.txt gt/labels/<frame>.label gt/boxes/<frame>.txt
//      gt/label_image_02/ gt/instance_image_02/ gt/depth_image_02/ <frame>.png
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "unilips/sim/imu.hpp"
#include "unilips/sim/lidar.hpp"
#include "unilips/sim/segmenter.hpp"
#include "unilips/sim/world.hpp"

namespace unilips::sim {

struct SimConfig {
  WorldConfig world;
  std::string lidar = "hdl64";    // hdl64 | longrange
  int frames = 100;               // LiDAR sweeps
  bool camera = true;             // render image_02 and its ground truth
  double camera_lag_s = 0.01;     // camera exposure after the LiDAR faces forward, s
  double calib_error_deg = 0.15;  // true camera rotation differs from the written calibration
  double calib_error_m = 0.01;    // ... and its translation, m
  ImuNoise imu;
  // The simulated 2D segmenter. Strength 0.62 puts its pixel mIoU on the rendered urban frames
  // at about 60 %, near the paper's f_seg (tests/sim/test_segmenter_on_render.cpp).
  SegmenterConfig segmenter = [] {
    SegmenterConfig s;
    s.strength = 0.62;
    return s;
  }();
  bool overwrite = false;  // replace an existing output folder
};

struct SimSummary {
  int frames = 0;
  double mean_points_per_scan = 0;
  double path_length_m = 0;
  double duration_s = 0;
  std::size_t static_triangles = 0;
  std::size_t moving_actors = 0;
  std::size_t parked_vehicles = 0;
  double seconds = 0;  // wall time
};

using Progress = std::function<void(int done, int total)>;

// Writes into OUT.partial and renames it to OUT when complete. Throws std::runtime_error when
// OUT exists and overwrite is off.
SimSummary simulate(const SimConfig& config, const std::filesystem::path& out,
                    const Progress& progress = {});

// The world a config produces (what simulate() renders), for tests and tools.
World worldFor(const SimConfig& config);

}  // namespace unilips::sim
