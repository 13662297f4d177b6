#pragma once
// Dense LiDAR frames from the refined static map (paper §3.4, "High-quality Accumulated Depth"):
// the part of M_refined around the frame's pose, moved into the sensor frame, plus the moving
// objects re-introduced at their pose at this time, occlusion-culled against everything nearer
// by the Adaptive Spherical Occlusion Culling, plus the raw scan itself.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "unilips/outputs/densify/occlusion_culling.hpp"
#include "unilips/outputs/densify/seen_through.hpp"
#include "unilips/outputs/densify/static_map_tiles.hpp"

namespace unilips::densify {

// A tracked moving object at this frame's time: its accumulated points in its box frame and the
// box pose in the sensor frame at this time.
struct PlacedObject {
  std::vector<Eigen::Vector3f> points_object;
  // More of its points, after points_object, held elsewhere (a track's accumulated cloud, less
  // the part from this frame's own scan, without a copy per frame); they must outlive the call.
  std::vector<std::span<const Eigen::Vector3f>> points_shared;
  Eigen::Isometry3d T_sensor_object = Eigen::Isometry3d::Identity();
  uint16_t label = 0;  // SemanticKITTI id given to every point of the object
};

struct DenseFrameConfig {
  double max_range_m = 250;  // map and object points farther from the sensor are dropped, m
  CullingConfig culling;
  // Map blocks hidden whole behind nearer points are skipped before their points are culled one
  // by one (StaticMapTiles::gatherVisible): the same dense frame, faster; false = every map
  // point in range goes through the culling (for comparison).
  bool skip_hidden_blocks = true;
  // Ours: map and object points the raw scan saw through are dropped (RawScanBins): object
  // points before the culling (so they hide nothing), map points after it (map points culled
  // behind a dropped one stay culled: the map is culled while it is gathered).
  SeenThroughConfig seen_through;
  // Only DenseFrame::points is filled (intensity, labels and source stay empty): for callers
  // that use the geometry alone (depth maps, density), 7 bytes less per point.
  bool points_only = false;
};

enum class PointSource : uint8_t { raw = 0, map = 1, object = 2 };

struct DenseFrame {
  std::vector<Eigen::Vector3f> points;  // sensor frame, m
  std::vector<float> intensity;         // raw returns: as measured; map and object points: 0
  std::vector<uint16_t> labels;         // SemanticKITTI ids
  std::vector<uint8_t> source;          // PointSource: 0 raw scan, 1 map, 2 moving object
};

// The dense frame at pose T_world_lidar: every raw point (real returns, moving ones included,
// always kept, at any range, and occluding), then the map points within max_range_m and the
// object points within max_range_m that survive occlusion culling against all points nearer in
// their bin (raw, map and object points alike), less those the raw scan saw through when
// config.seen_through is enabled. Map and object points carry intensity 0: the map
// keeps no intensity and an accumulated return's intensity does not transfer to another
// viewpoint. raw_intensity and raw_labels: one per raw point, or empty (then 0). Throws
// std::invalid_argument on a size mismatch or a culling configuration visibleMask rejects.
DenseFrame densifyFrame(const StaticMapTiles& map, const Eigen::Isometry3d& T_world_lidar,
                        const std::vector<Eigen::Vector3f>& raw_points,
                        const std::vector<float>& raw_intensity,
                        const std::vector<uint16_t>& raw_labels,
                        const std::vector<PlacedObject>& objects, const DenseFrameConfig& config);

// Working memory of densifyFrame, kept by a caller that densifies frame after frame (one per
// concurrent call): a frame's buffers run to tens of MB, and fresh ones cost more in page faults
// than the culling itself.
struct DenseFrameWorkspace {
  std::vector<Eigen::Vector3f> occluders;  // the raw points, then the object points kept
  std::vector<uint16_t> object_labels;
  std::vector<uint8_t> occluder_visible;
  CulledCrop culled;  // only with skip_hidden_blocks false (the map points go straight to out)
  std::optional<RawScanBins> free_space;
};

// The same dense frame into `out` (its previous contents are replaced, its capacity reused).
void densifyFrame(const StaticMapTiles& map, const Eigen::Isometry3d& T_world_lidar,
                  const std::vector<Eigen::Vector3f>& raw_points,
                  const std::vector<float>& raw_intensity, const std::vector<uint16_t>& raw_labels,
                  const std::vector<PlacedObject>& objects, const DenseFrameConfig& config,
                  DenseFrameWorkspace& work, DenseFrame& out);

}  // namespace unilips::densify
