#pragma once
// Map-level free-space cleaning of the static map M: a map point that scans of the whole log saw
// through (their rays in its direction returned from clearly beyond it) held a mover that f_mos
// missed, and is removed. The same visibility test as f_mos, but over every scan rather than a
// window of neighbours, which catches slow and parallel movers.
#include <Eigen/Geometry>
#include <vector>

#include "unilips/core/scan_source.hpp"
#include "unilips/mapping/static_map.hpp"

namespace unilips::mapping {

struct FreeSpaceConfig {
  int scan_stride = 2;                            // test against every n-th scan
  float range_image_res_deg = 0.4f;               // as f_mos
  int range_image_neighbourhood_px = 1;           // as f_mos: a scan's range = min over +-px
  float margin_m = 0.2f;                          // seen through when the scan's range exceeds the
  float margin_per_m = 0.005f;                    // point's by margin_m + margin_per_m * range
  float min_range_m = 2.0f, max_range_m = 80.0f;  // scans test points in this range band
  int min_conflicts = 2;                          // scans that saw through the point -> removed ...
  float conflict_ratio = 0.5f;    // ... and at least this share of the scans observing it
  float ground_cell_m = 1.0f;     // points within ground_height_m of the lowest map point
  float ground_height_m = 0.25f;  // of their cell's 3x3 neighbourhood are kept (road)
};

struct FreeSpaceResult {
  std::size_t tested = 0, removed = 0;
};

// scans: deskewed sensor-frame points; poses: T_world_scan. Removes points from `map` in place.
FreeSpaceResult removeSeenThrough(StaticMap& map, const core::ScanSource& scans,
                                  const std::vector<Eigen::Isometry3d>& poses,
                                  const FreeSpaceConfig& config = {});

}  // namespace unilips::mapping
