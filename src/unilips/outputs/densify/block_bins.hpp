#pragma once
// The spherical bins a block of the map can reach from the sensor (internal to the densify
// module): StaticMapTiles::gatherVisible skips a block when every one of them already holds a
// range that hides the block, so the span must hold every bin its points fall in (binOf), and
// the tighter it is the more blocks are skipped.
#include <Eigen/Core>

#include "unilips/outputs/densify/spherical_bins.hpp"

namespace unilips::densify::detail {

// Where a block's points lie relative to its centre c (sensor frame), m: within radius_m of c,
// and within the other three half widths of it along the sensor's z axis, across the horizontal
// line of sight and along it.
struct Reach {
  double radius_m = 0, z_half_m = 0, across_m = 0, along_m = 0;
};

// The Reach of a box with half sides half_extent_m along the world axes and its points within
// radius_m of its centre, the centre at c_sensor, seen from a sensor with rotation
// R_world_lidar.
Reach boxReach(const Eigen::Vector3d& c_sensor, double radius_m,
               const Eigen::Vector3d& half_extent_m, const Eigen::Matrix3d& R_world_lidar);

// Bins rows [row_lo, row_hi] x columns [col_lo, col_hi]; the columns may run past either end of
// the grid's and then wrap (col mod cols), fewer than cols of them in all.
struct BinSpan {
  long col_lo = 0, col_hi = -1, row_lo = 0, row_hi = -1;
  bool empty() const { return col_hi < col_lo || row_hi < row_lo; }
  long bins() const { return empty() ? 0 : (col_hi - col_lo + 1) * (row_hi - row_lo + 1); }
};

// Every bin that binOf can give a point within `reach` of c (sensor frame), its sensor-frame
// coordinates rounded to float: the azimuths within the sphere's and the box's angular half
// width of c's, the elevations between the steepest and the flattest the heights and
// horizontal distances allow, widened by a margin for binOf's approximate atan2 and rounding.
// Empty when c lies within 1.01 radii of the z axis or 2 radii of the sensor (no bound), or
// when the span would reach every column.
BinSpan reachedBins(const BinGrid& grid, const Eigen::Vector3d& c, const Reach& reach);

}  // namespace unilips::densify::detail
