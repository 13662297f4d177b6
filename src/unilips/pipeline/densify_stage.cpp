#include "unilips/pipeline/densify_stage.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

#include "unilips/io/image_png.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/outputs/densify/depth_map.hpp"
#include "unilips/pipeline/background_write.hpp"
#include "unilips/pipeline/frame_stream.hpp"
#include "unilips/pipeline/image_stage.hpp"
#include "unilips/pipeline/memory.hpp"
#include "unilips/pipeline/object_clouds.hpp"
#include "unilips/pipeline/timing.hpp"

namespace unilips::pipeline {
namespace fs = std::filesystem;
namespace {

// The dense points the camera can see: the occlusion culling again, about the camera centre
// (the dense frame was culled about the LiDAR; the camera looks from elsewhere, and a z-buffer
// alone lets background points through the gaps between foreground points). Only called with
// config.cull_per_camera.
std::vector<Eigen::Vector3f> visibleFrom(const std::vector<Eigen::Vector3f>& points_lidar,
                                         const core::Camera& camera,
                                         const DensifyStageConfig& config) {
  // Only the points in the image (a 10 % margin) can reach the depth map or hide one that does.
  const Eigen::Isometry3f T = camera.T_cam_lidar.cast<float>();
  const Eigen::Matrix<float, 3, 4> P = camera.P.cast<float>();
  const float mu = 0.1f * static_cast<float>(camera.width),
              mv = 0.1f * static_cast<float>(camera.height);
  std::vector<Eigen::Vector3f> in_camera;
  std::vector<std::size_t> index;
  in_camera.reserve(points_lidar.size() / 3);
  index.reserve(points_lidar.size() / 3);
  for (std::size_t k = 0; k < points_lidar.size(); ++k) {
    const Eigen::Vector3f q = T * points_lidar[k];
    if (!(q.z() > 0.1f)) continue;
    const Eigen::Vector3f h = P * q.homogeneous();
    const float u = h.x() / h.z(), v = h.y() / h.z();
    if (u < -mu || v < -mv || u > static_cast<float>(camera.width) + mu ||
        v > static_cast<float>(camera.height) + mv)
      continue;
    in_camera.push_back(q);
    index.push_back(k);
  }
  const std::vector<uint8_t> visible = densify::visibleMask(in_camera, config.frame.culling);
  std::vector<Eigen::Vector3f> out;
  out.reserve(in_camera.size());
  for (std::size_t j = 0; j < in_camera.size(); ++j)
    if (visible[j]) out.push_back(points_lidar[index[j]]);
  return out;
}

// A frame's working memory, taken from a pool for the frame's task and given back after it:
// the buffers (tens of MB) are reused from frame to frame instead of faulted in afresh, for the
// whole stage. There are as many sets as frames ever ran at once (two on two cores), each as
// large as the largest frame it served needed. Freeing a set every 8 frames, as before, held
// more, not less (1000 frames: 741 MB peak against 686 MB kept): the regrown buffers came from
// the allocator's arenas, fragmented by the freed ones. A pool, not thread-local storage: a
// thread waiting inside a frame's nested parallel loop may run another frame.
struct FrameBuffers {
  densify::DenseFrameWorkspace work;
  densify::DenseFrame frame;
};

class BufferPool {
 public:
  std::unique_ptr<FrameBuffers> take() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return std::make_unique<FrameBuffers>();
    std::unique_ptr<FrameBuffers> b = std::move(free_.back());
    free_.pop_back();
    return b;
  }
  void giveBack(std::unique_ptr<FrameBuffers> b) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(b));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<FrameBuffers>> free_;
};

// The dense frame's point counts by range and, per camera with ground truth, the dense and raw
// depth maps' error sums.
struct FrameProducts {
  std::size_t dense_points = 0, raw_points = 0;
  eval::DensityAccumulator density;
  std::vector<eval::DepthEvaluator::ImageSums> dense_depth, raw_depth;
};

}  // namespace

DensifyStageResult runDensify(const io::Sequence& seq, const core::ScanSource& scans,
                              const std::vector<Eigen::Isometry3d>& poses,
                              std::vector<Eigen::Vector3f> map_points,
                              const std::vector<uint16_t>& map_labels,
                              const std::vector<uint8_t>& in_refined,
                              const ScanValues<uint16_t>& labels, const ScanValues<uint8_t>& moving,
                              const std::vector<boxes::Track>& tracks,
                              const DensifyStageConfig& config, const fs::path& out,
                              const Progress& progress) {
  DensifyStageResult r;
  if (!config.enabled) return r;
  r.ran = true;
  const auto t0 = Clock::now();
  // M_refined: the map points flagged in_refined, tiled without a copy of them (a copy, when the
  // labels or flags do not cover the map point for point). The tracked objects' clouds are
  // gathered meanwhile: the two set-ups are independent, and neither keeps both cores busy.
  std::optional<densify::StaticMapTiles> tiled;
  std::vector<ObjectCloud> clouds;
  tbb::parallel_invoke(
      [&] {
        if (map_labels.size() == map_points.size() && in_refined.size() == map_points.size()) {
          tiled.emplace(map_points, map_labels, in_refined);
          return;
        }
        std::vector<Eigen::Vector3f> refined;
        std::vector<uint16_t> refined_labels;
        for (std::size_t m = 0; m < map_points.size() && m < in_refined.size(); ++m)
          if (in_refined[m]) {
            refined.push_back(map_points[m]);
            refined_labels.push_back(m < map_labels.size() ? map_labels[m] : 0);
          }
        tiled.emplace(std::move(refined), std::move(refined_labels));
      },
      [&] {
        if (config.tracked_objects)
          clouds = objectClouds(scans, poses, moving, tracks, config.object_margin_m,
                                config.object_voxel_m);
      });
  const densify::StaticMapTiles& tiles = *tiled;
  std::vector<Eigen::Vector3f>().swap(map_points);  // the tiles hold their own sorted copy
  releaseFreedMemory();
  const auto& cameras = seq.cameras();
  eval::DepthEvaluator dense_eval(eval::DepthEvalConfig{config.bin_edges_m, {}});
  eval::DepthEvaluator raw_eval(eval::DepthEvalConfig{config.bin_edges_m, {}});
  eval::DensityAccumulator density(config.bin_edges_m);
  const std::size_t n = scans.size();
  BufferPool pool;
  BackgroundWrite scan_write;  // declared after the pool: its destructor waits for the write
  std::mutex scan_write_mutex;
  densify::DenseFrameConfig frame_config = config.frame;
  frame_config.points_only = !config.write_scans;  // intensities and labels go only to the scans
  const auto frame = [&](std::size_t i, FrameProducts& p) {
    // A frame the LiDAR branch skipped (empty or unreadable scan) has no raw points: its dense
    // frame is the map and the tracked objects at its pose. The input is read again only for
    // the intensities, which only the dense scans carry.
    const auto scan = scans.scan(i);
    const core::PointCloud raw =
        scan->empty() || !config.write_scans ? core::PointCloud{} : seq.scan(i);
    const std::vector<float>& intensity =
        raw.intensity.size() == scan->size() ? raw.intensity : std::vector<float>{};
    const auto objects = config.tracked_objects
                             ? placedObjects(tracks, clouds, poses[i], static_cast<int>(i))
                             : std::vector<densify::PlacedObject>{};
    std::unique_ptr<FrameBuffers> buffers = pool.take();
    densify::DenseFrame& d = buffers->frame;
    densify::densifyFrame(tiles, poses[i], *scan, intensity, labels.get(i), objects, frame_config,
                          buffers->work, d);
    const std::string name = seq.frameName(i);
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      core::Camera camera = cameras[c];  // as of the exposure: T_cam_lidar * T_exposure_scan
      if (config.compensate_ego_motion)
        camera.T_cam_lidar = camera.T_cam_lidar * exposureFromScan(seq, c, i, poses);
      cv::Mat depth = config.cull_per_camera
                          ? densify::projectDepth(visibleFrom(d.points, camera, config), camera)
                          : densify::projectDepth(d.points, camera);
      densify::cullDepthImage(depth, config.depth_window_half_px, config.frame.culling.base_m,
                              config.frame.culling.alpha, config.depth_edge_half_px);
      io::writeDepthPng(out / "dense" / ("depth_" + camera.name) / (name + ".png"), depth);
      const auto gt = seq.depth(c, i);
      if (!gt) continue;
      p.dense_depth.push_back(dense_eval.imageSums(*gt, depth));
      p.raw_depth.push_back(raw_eval.imageSums(*gt, densify::projectDepth(*scan, camera)));
    }
    p.dense_points = d.points.size();
    p.raw_points = scan->size();
    p.density = eval::DensityAccumulator(config.bin_edges_m);
    p.density.addPoints(d.points, *scan);
    if (!config.write_scans) {
      pool.giveBack(std::move(buffers));
      return;
    }
    // The dense scan goes to disk on a thread of its own, its buffers back to the pool after:
    // the write waits for the device (past the page cache, about 8 ms for a 17 MB frame), which
    // would hold one of the frames' cores. One write at a time; a failed one is rethrown here
    // by the next frame, or at the end of the stage.
    const std::lock_guard<std::mutex> lock(scan_write_mutex);
    scan_write.start([&pool, b = std::move(buffers),
                      path = out / "dense" / "velodyne" / (name + ".bin")]() mutable {
      io::writeKittiBin(path, b->frame.points, b->frame.intensity);
      pool.giveBack(std::move(b));
    });
  };
  // Frames stream through a pipeline (frame_stream.hpp), their scores added in frame order
  // (deterministic).
  constexpr std::size_t kInFlight = 4;
  std::vector<FrameProducts> slots(kInFlight);  // frame i's products: slot i % kInFlight
  const auto makeFrame = [&](std::size_t i) {
    slots[i % kInFlight] = FrameProducts();
    frame(i, slots[i % kInFlight]);
  };
  const auto addFrame = [&](std::size_t i) {
    FrameProducts p = std::move(slots[i % kInFlight]);
    r.dense_points += p.dense_points;
    r.raw_points += p.raw_points;
    density.merge(p.density);
    for (std::size_t k = 0; k < p.dense_depth.size(); ++k) {
      dense_eval.add(p.dense_depth[k]);
      raw_eval.add(p.raw_depth[k]);
    }
    if (progress) progress("densify", static_cast<int>(i + 1), static_cast<int>(n));
  };
  streamFrames(n, kInFlight, makeFrame, addFrame);
  scan_write.wait();
  if (progress) progress("densify", static_cast<int>(n), static_cast<int>(n));
  r.density_ratio = density.ratio();
  std::size_t dense_all = 0, raw_all = 0;
  for (std::size_t b = 0; b < density.denseCounts().size(); ++b) {
    dense_all += density.denseCounts()[b];
    raw_all += density.rawCounts()[b];
  }
  r.density_ratio_all = raw_all ? static_cast<double>(dense_all) / static_cast<double>(raw_all)
                                : std::numeric_limits<double>::quiet_NaN();
  r.has_depth_scores = dense_eval.imagesAdded() > 0;
  if (r.has_depth_scores) {
    r.dense_depth = dense_eval.result();
    r.raw_depth = raw_eval.result();
  }
  r.densify_s = secondsSince(t0);
  return r;
}

}  // namespace unilips::pipeline
