#pragma once
// The image branch over a sequence (§3.2): 2D label maps from a LabelSource, lifted onto every
// deskewed scan with the occlusion-aware visibility rule. Scans are moved to each image's
// exposure time with the refined poses (the camera fires a little after the scan's reference
// time; at 10 m/s a 10 ms lag is 10 cm). With ground truth, the lifted labels are scored with
// and without the occlusion mask over the points inside the camera view.
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "unilips/core/scan_source.hpp"
#include "unilips/eval/semantic.hpp"
#include "unilips/image/lifting.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/label_source.hpp"
#include "unilips/pipeline/lidar_branch.hpp"
#include "unilips/pipeline/scan_values.hpp"

namespace unilips::pipeline {

struct ImageStageConfig {
  LabelSourceConfig labels;
  image::LiftingConfig lifting;
  bool compensate_ego_motion = true;  // move scans to the exposure time when the log has it
};

struct ImageStageResult {
  bool ran = false;             // false: no label source (stage skipped)
  std::string source;           // LabelSource::describe()
  ScanValues<uint16_t> lifted;  // per frame, per point (0 = no label)
  ScanValues<uint8_t> in_view;  // per frame, per point: inside a camera image
  std::size_t points_inside = 0, points_occluded = 0, points_labelled = 0;
  std::size_t frames_without_maps = 0;            // frames where no camera had a label map
  bool has_scores = false;                        // the log has per-point ground truth
  eval::ConfusionMatrix with_mask, without_mask;  // over points inside the camera view
  double lifting_s = 0;  // wall time, label-map reading included, scoring excluded
};

// One frame: label maps of every camera (empty Mat = none) lifted onto the deskewed points.
// T_world_scan: the refined pose of every frame (used to interpolate the exposure poses).
// workspace (optional): lift()'s buffers, kept by the caller from frame to frame.
image::LiftResult liftFrame(const io::Sequence& seq, std::size_t frame,
                            const std::vector<Eigen::Vector3f>& points,
                            const std::vector<cv::Mat>& label_maps,
                            const std::vector<Eigen::Isometry3d>& T_world_scan,
                            const ImageStageConfig& config,
                            image::LiftWorkspace* workspace = nullptr);

// The scan-to-exposure transform of camera c at frame i (identity without an image time).
Eigen::Isometry3d exposureFromScan(const io::Sequence& seq, std::size_t camera, std::size_t frame,
                                   const std::vector<Eigen::Isometry3d>& T_world_scan);

// Frames are read and lifted on TBB's threads, a few at a time (LabelSource::concurrent; one
// at a time otherwise), and taken up in frame order: the results are those of a frame-by-frame
// loop. lifting_s is the stage's wall time less the share of its frames' task time that went to
// scoring (which runs in the same tasks).
// seg2d_dir (optional): where maps computed here (the ensemble) are written as
// <seg2d_dir>/<camera>/<frame>.png, SemanticKITTI ids. work_dir (optional): where the lifted
// labels and in-view flags are kept (ScanValues on disk); empty = in memory.
ImageStageResult runImageStage(const io::Sequence& seq, const core::ScanSource& scans,
                               const std::vector<Eigen::Isometry3d>& T_world_scan,
                               const ImageStageConfig& config, const Progress& progress = {},
                               const std::filesystem::path& seg2d_dir = {},
                               const std::filesystem::path& work_dir = {});
// The same with a source made beforehand (makeLabelSource), e.g. to fail on a bad model before
// the LiDAR branch runs; nullptr = stage skipped.
ImageStageResult runImageStage(const io::Sequence& seq, const core::ScanSource& scans,
                               const std::vector<Eigen::Isometry3d>& T_world_scan,
                               const ImageStageConfig& config, const LabelSource* source,
                               const Progress& progress = {},
                               const std::filesystem::path& seg2d_dir = {},
                               const std::filesystem::path& work_dir = {});

}  // namespace unilips::pipeline
