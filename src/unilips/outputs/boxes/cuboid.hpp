#pragma once
// Cuboid fitting (§3.4 "3D Bounding Boxes": "the minimum enclosing cuboid ... a minimum size;
// PCA to get an initial estimate of the yaw").
//
// The box is upright (yaw only). Its yaw starts from the principal axis of the bird's-eye-view
// points (PCA of x, y) and is then searched within +-yaw_search_deg of it for the minimum-area
// enclosing rectangle of the x/y points. Areas are evaluated on the convex hull, on a grid of
// yaw_step_deg plus the directions of the hull's edges (the minimum-area rectangle of a point
// set has a side along a hull edge, Freeman and Shapira 1975, so the minimum inside the window is
// exact, not limited by the step). A partial LiDAR view is often an L (two sides, no top): its
// hull is a right triangle, whose rectangles along the legs and along the hypotenuse have the
// same area. So among the yaws whose area is within area_tolerance of the minimum, the one whose
// points lie closest to the rectangle's sides wins (mean distance to the nearest side, the
// closeness criterion of Zhang et al. 2017, "Efficient L-shape fitting"). z spans the points.
// The length is the longer side and the yaw its direction, in (-pi/2, pi/2] (a box is symmetric
// under a half turn).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "unilips/core/box.hpp"

namespace unilips::boxes {

struct CuboidConfig {
  // Half-width of the yaw window around the PCA axis (deg). 45 spans every orientation (a
  // rectangle repeats every 90 deg), which L-shaped partial views need: PCA of an L with equal
  // arms points along its diagonal, 45 deg off.
  double yaw_search_deg = 45.0;
  double yaw_step_deg = 1.0;  // grid step of the search (deg, > 0)
  // Relative excess over the minimum area within which rectangles compete on closeness (>= 0).
  // Ours: 5 %, a few times the area noise of a sampled L, far below the 49 % that the enclosing
  // rectangle of a 4.4 x 1.8 m car grows by 10 deg off its yaw.
  double area_tolerance = 0.05;
};

// The box of the points (in their frame). Empty input: a zero box. One point, or points on one
// vertical line: zero length and width at the point. Collinear points in x/y: zero width along
// their line. label, track_id, score, num_points, moving and velocity are left at their defaults.
core::Box3 fitCuboid(const std::vector<Eigen::Vector3f>& points, const CuboidConfig& config = {});

// Grows each dimension of `box` that is below its minimum to that minimum, away from the sensor:
// LiDAR sees only the near side of an object, so the face toward the sensor stays where it was
// measured and the far face moves out. The direction per axis (length along yaw, width across,
// height along z) is the sign of (centre - sensor) on that axis; when the sensor lies on the
// box's mid-plane of that axis (|offset| < 1 mm), both faces move by half. If the width ends up
// longer than the length, the two are swapped and the yaw turned by 90 deg (length >= width).
void enforceMinimumSize(core::Box3& box, const Eigen::Vector3d& sensor_xyz,
                        const Eigen::Vector3d& min_lwh);

// Minimum box size (length, width, height; m) per SemanticKITTI class, static or moving-* id.
// Ours (the paper gives none): a little below the common size of each class in KITTI and
// nuScenes, so that small real objects are not inflated beyond the truth:
//   car 3.5 x 1.5 x 1.3, truck 5.5 x 2.0 x 2.2, bus 8.0 x 2.4 x 2.6, on-rails 10 x 2.4 x 2.8,
//   other-vehicle 3.0 x 1.5 x 1.4, person 0.4 x 0.4 x 1.2, bicyclist and bicycle 1.4 x 0.5 x 1.2,
//   motorcyclist and motorcycle 1.6 x 0.6 x 1.2; other classes 0 (no minimum).
Eigen::Vector3d minimumSizeFor(uint16_t label);

}  // namespace unilips::boxes
