#include "unilips/pipeline/image_stage.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <exception>

#include "unilips/core/se3.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/pipeline/frame_stream.hpp"
#include "unilips/pipeline/timing.hpp"

namespace unilips::pipeline {
namespace {

// One frame of the stage, made by one task and taken up in frame order.
struct Frame {
  bool any = false;          // some camera had a label map
  std::size_t points = 0;    // of the scan
  image::LiftResult lifted;  // filled when any && points
  std::size_t labelled = 0;
  bool scored = false;  // the log has ground truth for the frame
  eval::ConfusionMatrix with_mask, without_mask;
  double lift_s = 0, eval_s = 0;  // task time
  std::exception_ptr error;       // thrown in frame order
};

// Frames in flight at once: a few per core keep both cores busy while one frame waits to be
// taken up; each holds its lifted labels (about 0.5 MB for an hdl64 scan).
constexpr std::size_t kInFlight = 8;

}  // namespace

Eigen::Isometry3d exposureFromScan(const io::Sequence& seq, std::size_t camera, std::size_t frame,
                                   const std::vector<Eigen::Isometry3d>& T_world_scan) {
  const auto t_exposure = seq.imageTime(camera, frame);
  const std::size_t n = T_world_scan.size();
  if (!t_exposure || n < 2 || frame >= n) return Eigen::Isometry3d::Identity();
  // The pose at the exposure, interpolated (or extrapolated by the nearest interval's motion)
  // between the frames around it.
  const double t = *t_exposure;
  std::size_t a = frame;
  if (t < seq.frameTime(frame) && a > 0) --a;
  if (a + 1 >= n) a = n - 2;
  const double ta = seq.frameTime(a), tb = seq.frameTime(a + 1);
  if (!(tb > ta)) return Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d T_world_exposure =
      core::interpolate(T_world_scan[a], T_world_scan[a + 1], (t - ta) / (tb - ta));
  return T_world_exposure.inverse() * T_world_scan[frame];
}

image::LiftResult liftFrame(const io::Sequence& seq, std::size_t frame,
                            const std::vector<Eigen::Vector3f>& points,
                            const std::vector<cv::Mat>& label_maps,
                            const std::vector<Eigen::Isometry3d>& T_world_scan,
                            const ImageStageConfig& config, image::LiftWorkspace* workspace) {
  std::vector<image::CameraView> views;
  for (std::size_t c = 0; c < label_maps.size() && c < seq.cameras().size(); ++c) {
    if (label_maps[c].empty()) continue;
    image::CameraView v{&seq.cameras()[c], label_maps[c], Eigen::Isometry3d::Identity()};
    if (config.compensate_ego_motion)
      v.T_exposure_scan = exposureFromScan(seq, c, frame, T_world_scan);
    views.push_back(std::move(v));
  }
  if (workspace) return image::lift(points, views, config.lifting, *workspace);
  return image::lift(points, views, config.lifting);
}

ImageStageResult runImageStage(const io::Sequence& seq, const core::ScanSource& scans,
                               const std::vector<Eigen::Isometry3d>& T_world_scan,
                               const ImageStageConfig& config, const Progress& progress,
                               const std::filesystem::path& seg2d_dir,
                               const std::filesystem::path& work_dir) {
  const auto source = makeLabelSource(config.labels, seq);
  return runImageStage(seq, scans, T_world_scan, config, source.get(), progress, seg2d_dir,
                       work_dir);
}

ImageStageResult runImageStage(const io::Sequence& seq, const core::ScanSource& scans,
                               const std::vector<Eigen::Isometry3d>& T_world_scan,
                               const ImageStageConfig& config, const LabelSource* source,
                               const Progress& progress, const std::filesystem::path& seg2d_dir,
                               const std::filesystem::path& work_dir) {
  const auto start = std::chrono::steady_clock::now();
  ImageStageResult r;
  if (!source) return r;
  r.ran = true;
  r.source = source->describe();
  const std::size_t n = seq.numFrames();
  if (!work_dir.empty()) {
    r.lifted = ScanValues<uint16_t>::onDisk(work_dir, "lifted_labels");
    r.in_view = ScanValues<uint8_t>::onDisk(work_dir, "lifted_in_view");
  }
  r.lifted.resize(n);
  r.in_view.resize(n);
  ImageStageConfig no_mask = config;
  no_mask.lifting.occlusion_mask = false;
  tbb::enumerable_thread_specific<image::LiftWorkspace> workspaces;
  std::vector<Frame> frames(kInFlight);
  double lift_s = 0, eval_s = 0;  // task time of all frames

  const auto makeFrameIsolated = [&](Frame& f, std::size_t i) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<cv::Mat> maps(seq.cameras().size());
      for (std::size_t c = 0; c < maps.size(); ++c) {
        maps[c] = source->labels(c, i);
        if (source->computed() && !seg2d_dir.empty() && !maps[c].empty())
          io::writeLabelPng(seg2d_dir / seq.cameras()[c].name / (seq.frameName(i) + ".png"),
                            maps[c]);
        f.any = f.any || !maps[c].empty();
      }
      const auto scan = i < scans.size() ? scans.scan(i) : nullptr;
      f.points = scan ? scan->size() : 0;
      if (f.points == 0 || !f.any) {
        f.lift_s = secondsSince(t0);
        return;
      }
      image::LiftWorkspace& ws = workspaces.local();
      f.lifted = liftFrame(seq, i, *scan, maps, T_world_scan, config, &ws);
      f.labelled = static_cast<std::size_t>(std::count_if(
          f.lifted.labels.begin(), f.lifted.labels.end(), [](uint16_t l) { return l; }));
      f.lift_s = secondsSince(t0);
      const auto eval_start = std::chrono::steady_clock::now();
      const auto gt = seq.labels(i);
      if (gt && gt->size() == f.points) {
        f.scored = true;
        const image::LiftResult raw = liftFrame(seq, i, *scan, maps, T_world_scan, no_mask, &ws);
        for (std::size_t k = 0; k < f.points; ++k) {
          if (f.lifted.view[k] == image::PointView::kOutside) continue;
          const auto truth = static_cast<uint16_t>((*gt)[k] & 0xFFFFu);
          f.with_mask.add(f.lifted.labels[k], truth);
          f.without_mask.add(raw.labels[k], truth);
        }
      }
      f.eval_s = secondsSince(eval_start);
    } catch (...) {
      f.error = std::current_exception();
    }
  };
  // Isolated: a thread waiting inside a frame's nested parallel work (OpenCV's filters run on
  // TBB) must not start another frame, which would take the same thread's workspace.
  const auto makeFrame = [&](std::size_t i) {
    Frame& f = frames[i % kInFlight];
    f = Frame{};
    tbb::this_task_arena::isolate([&] { makeFrameIsolated(f, i); });
  };

  const auto addFrame = [&](std::size_t i) {
    if (progress) progress("lifting", static_cast<int>(i), static_cast<int>(n));
    Frame& f = frames[i % kInFlight];
    if (f.error) std::rethrow_exception(f.error);
    lift_s += f.lift_s;
    eval_s += f.eval_s;
    if (!f.any) ++r.frames_without_maps;
    if (f.points == 0 || !f.any) {
      r.lifted.set(i, std::vector<uint16_t>(f.points, 0));
      r.in_view.set(i, std::vector<uint8_t>(f.points, 0));
      return;
    }
    r.points_inside += f.lifted.inside;
    r.points_occluded += f.lifted.occluded;
    r.points_labelled += f.labelled;
    if (f.scored) {
      r.has_scores = true;
      r.with_mask.merge(f.with_mask);
      r.without_mask.merge(f.without_mask);
    }
    std::vector<uint8_t> in_view(f.points);
    for (std::size_t k = 0; k < f.points; ++k)
      in_view[k] = f.lifted.view[k] != image::PointView::kOutside;
    r.lifted.set(i, std::move(f.lifted.labels));
    r.in_view.set(i, std::move(in_view));
    f.lifted = {};
  };

  streamFrames(n, source->concurrent() ? kInFlight : 1, makeFrame, addFrame);
  if (progress) progress("lifting", static_cast<int>(n), static_cast<int>(n));
  // Scoring ran inside the frames' tasks, beside the lifting of other frames: its share of the
  // task time is taken off the wall time.
  const double wall_s = secondsSince(start);
  r.lifting_s = lift_s + eval_s > 0 ? wall_s * lift_s / (lift_s + eval_s) : wall_s;
  return r;
}

}  // namespace unilips::pipeline
