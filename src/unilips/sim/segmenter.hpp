#pragma once
// Simulated 2D segmenter: turns a ground-truth label image into the kind of label image a
// foundation-model ensemble (SAM masks + OneFormer + CLIP, the paper's f_seg) produces.
//
// Stages, each with its own seeded random stream (so changing one knob never reshuffles the
// others, and the errors at a higher strength contain those at a lower one):
//  1. regions: connected components of (class, instance); large "stuff" regions (road,
//     sidewalk, building, vegetation, ...) are split into Voronoi pieces like SAM masks;
//  2. per region / piece: a class confusion (car -> truck, parking -> road, ...), or a miss
//     (thin and small objects take the class of the neighbour they share most border with);
//  3. boundary bleeding: object masks (vehicles, humans, poles, signs, trunks) grow outward into
//     the background by a random width per object, as masks that are a bit too big;
//  4. boundary jitter: a smooth random displacement field warps every class border;
//  5. spurious blobs: random filled ellipses of a plausible wrong class.
// Every error knob is scaled by `strength` (probabilities are multiplied and clamped to 1).
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "unilips/core/labels.hpp"

namespace unilips::sim {

// A region whose (static) class is `from` is predicted as `to` with probability `probability`
// (per region / stuff piece, at strength 1). Several entries with the same `from` are exclusive
// alternatives; their scaled probabilities are clamped to sum at most 1.
struct ClassConfusion {
  uint16_t from = 0;
  uint16_t to = 0;
  double probability = 0.0;
};

struct SegmenterConfig {
  double strength = 1.0;  // 0 = perfect copy of the ground truth; 1 = default error level; up to ~2

  // A 2D segmenter cannot see motion: moving-* ids are output as their static class
  // (moving-car -> car). false keeps them (then strength 0 returns the input bit for bit).
  bool strip_moving = true;

  // --- 1. regions (structure, not scaled by strength)
  int stuff_piece_px = 110;  // mean side (px) of the Voronoi pieces large stuff regions are
                             // split into (one SAM mask each); <= 0: stuff regions stay whole

  // --- 2. region-level errors
  // Confusions per region (objects: one instance; stuff: one piece). Defaults follow what the
  // ensemble gets wrong on KITTI; the paper notes f_seg never outputs parking, bicyclist,
  // motorcyclist, other-ground or trunk: raise those entries towards 1 to reproduce that.
  std::vector<ClassConfusion> confusions = {
      {core::label::kCar, core::label::kTruck, 0.05},
      {core::label::kCar, core::label::kOtherVehicle, 0.02},
      {core::label::kTruck, core::label::kCar, 0.25},
      {core::label::kTruck, core::label::kOtherVehicle, 0.05},
      {core::label::kBus, core::label::kTruck, 0.30},
      {core::label::kOtherVehicle, core::label::kTruck, 0.25},
      {core::label::kOtherVehicle, core::label::kCar, 0.15},
      {core::label::kBicycle, core::label::kMotorcycle, 0.15},
      {core::label::kMotorcycle, core::label::kBicycle, 0.20},
      {core::label::kPerson, core::label::kBicyclist, 0.05},
      {core::label::kBicyclist, core::label::kPerson, 0.30},
      {core::label::kBicyclist, core::label::kBicycle, 0.05},
      {core::label::kMotorcyclist, core::label::kBicyclist, 0.30},
      {core::label::kMotorcyclist, core::label::kPerson, 0.30},
      {core::label::kRoad, core::label::kSidewalk, 0.05},
      {core::label::kRoad, core::label::kParking, 0.02},
      {core::label::kSidewalk, core::label::kRoad, 0.12},
      {core::label::kSidewalk, core::label::kTerrain, 0.04},
      {core::label::kParking, core::label::kRoad, 0.35},
      {core::label::kParking, core::label::kSidewalk, 0.10},
      {core::label::kOtherGround, core::label::kSidewalk, 0.30},
      {core::label::kOtherGround, core::label::kTerrain, 0.30},
      {core::label::kTerrain, core::label::kVegetation, 0.15},
      {core::label::kTerrain, core::label::kSidewalk, 0.04},
      {core::label::kVegetation, core::label::kTerrain, 0.06},
      {core::label::kVegetation, core::label::kBuilding, 0.02},
      {core::label::kBuilding, core::label::kFence, 0.03},
      {core::label::kBuilding, core::label::kVegetation, 0.02},
      {core::label::kFence, core::label::kBuilding, 0.15},
      {core::label::kFence, core::label::kVegetation, 0.10},
      {core::label::kOtherStructure, core::label::kBuilding, 0.40},
      {core::label::kTrunk, core::label::kVegetation, 0.15},
      {core::label::kTrafficSign, core::label::kPole, 0.10},
      {core::label::kPole, core::label::kTrafficSign, 0.03},
  };
  // Thin classes are often missed entirely: the whole region takes its neighbour's class.
  std::vector<uint16_t> thin_classes = {core::label::kPole, core::label::kTrafficSign,
                                        core::label::kTrunk};
  double p_miss_thin = 0.20;  // probability per thin region
  // Distant / small objects: a region (not a stuff piece) under small_region_px pixels is
  // missed with probability p_miss_small (its neighbour's class wins).
  int small_region_px = 150;  // px, not scaled by strength
  double p_miss_small = 0.40;

  // --- 3. boundary bleeding of objects (vehicles, humans, pole, sign, trunk, other-object)
  double bleed_px = 1.5;  // mean outward growth (px); per object uniform in [0, 2 * bleed_px]

  // --- 4. boundary jitter: smooth random warp of the whole label map
  double jitter_px = 1.0;    // displacement amplitude (px, per axis, uniform in +-jitter_px)
  int jitter_scale_px = 32;  // spatial period of the displacement field (px), not scaled

  // --- 5. spurious blobs
  double blobs_per_image = 4.0;  // mean number of blobs (Poisson)
  int blob_min_axis_px = 4;      // semi-axis range of a blob ellipse (px), not scaled
  int blob_max_axis_px = 30;
  // Blob class: a confusion partner of the class under the blob centre if it has one, else one
  // of these (never the centre class itself). Blobs are not placed on label 0 (sky/unknown).
  std::vector<uint16_t> blob_classes = {core::label::kCar,      core::label::kPerson,
                                        core::label::kPole,     core::label::kVegetation,
                                        core::label::kBuilding, core::label::kTerrain,
                                        core::label::kSidewalk, core::label::kFence};
};

// gt_labels: CV_16UC1 SemanticKITTI ids (0 = sky/unknown); gt_instances: CV_16UC1 instance ids
// (0 = none) of the same size, or empty (then regions are connected components per class).
// Returns CV_16UC1 predicted ids, deterministic for (inputs, config, seed); with strip_moving no
// moving-* id is output. Label 0 regions are passed through (never confused nor missed), but
// bleeding, jitter and blobs may cover their borders.
// Throws std::invalid_argument on a wrong type or size.
cv::Mat simulateSegmenter(const cv::Mat& gt_labels, const cv::Mat& gt_instances,
                          const SegmenterConfig& config, uint64_t seed);

}  // namespace unilips::sim
