#include "unilips/pipeline/image_stage.hpp"

#include <algorithm>
#include <chrono>

#include "unilips/core/se3.hpp"
#include "unilips/io/image_png.hpp"

namespace unilips::pipeline {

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
                            const ImageStageConfig& config) {
  std::vector<image::CameraView> views;
  for (std::size_t c = 0; c < label_maps.size() && c < seq.cameras().size(); ++c) {
    if (label_maps[c].empty()) continue;
    image::CameraView v{&seq.cameras()[c], label_maps[c], Eigen::Isometry3d::Identity()};
    if (config.compensate_ego_motion)
      v.T_exposure_scan = exposureFromScan(seq, c, frame, T_world_scan);
    views.push_back(std::move(v));
  }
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
  double eval_s = 0;  // scoring against ground truth, not part of the stage's runtime
  ImageStageConfig no_mask = config;
  no_mask.lifting.occlusion_mask = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (progress) progress("lifting", static_cast<int>(i), static_cast<int>(n));
    std::vector<cv::Mat> maps(seq.cameras().size());
    bool any = false;
    for (std::size_t c = 0; c < maps.size(); ++c) {
      maps[c] = source->labels(c, i);
      if (source->computed() && !seg2d_dir.empty() && !maps[c].empty())
        io::writeLabelPng(seg2d_dir / seq.cameras()[c].name / (seq.frameName(i) + ".png"), maps[c]);
      any = any || !maps[c].empty();
    }
    if (!any) ++r.frames_without_maps;
    static const std::vector<Eigen::Vector3f> kNoPoints;
    const auto scan = i < scans.size() ? scans.scan(i) : nullptr;
    const auto& points = scan ? *scan : kNoPoints;
    if (points.empty() || !any) {
      r.lifted.set(i, std::vector<uint16_t>(points.size(), 0));
      r.in_view.set(i, std::vector<uint8_t>(points.size(), 0));
      continue;
    }
    const image::LiftResult lifted = liftFrame(seq, i, points, maps, T_world_scan, config);
    r.points_inside += lifted.inside;
    r.points_occluded += lifted.occluded;
    r.points_labelled += static_cast<std::size_t>(
        std::count_if(lifted.labels.begin(), lifted.labels.end(), [](uint16_t l) { return l; }));
    const auto eval_start = std::chrono::steady_clock::now();
    const auto gt = seq.labels(i);
    if (gt && gt->size() == points.size()) {
      r.has_scores = true;
      const image::LiftResult raw = liftFrame(seq, i, points, maps, T_world_scan, no_mask);
      for (std::size_t k = 0; k < points.size(); ++k) {
        if (lifted.view[k] == image::PointView::kOutside) continue;
        const auto truth = static_cast<uint16_t>((*gt)[k] & 0xFFFFu);
        r.with_mask.add(lifted.labels[k], truth);
        r.without_mask.add(raw.labels[k], truth);
      }
    }
    eval_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - eval_start).count();
    std::vector<uint8_t> in_view(points.size());
    for (std::size_t k = 0; k < points.size(); ++k)
      in_view[k] = lifted.view[k] != image::PointView::kOutside;
    r.lifted.set(i, lifted.labels);
    r.in_view.set(i, std::move(in_view));
  }
  if (progress) progress("lifting", static_cast<int>(n), static_cast<int>(n));
  r.lifting_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - eval_s;
  return r;
}

}  // namespace unilips::pipeline
