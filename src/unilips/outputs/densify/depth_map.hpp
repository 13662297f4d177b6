#pragma once
// Sparse depth images from (dense) LiDAR frames (paper §3.4: the dense frames are the depth
// supervision for image networks), in the KITTI depth convention: a pixel holds the depth of the
// nearest point projecting into it, depth = the point's z along the optical axis of the camera
// (the third homogeneous coordinate of P * p_cam, i.e. z in the rectified camera frame shifted by
// P(2,3), which is 0 for KITTI's rectified projections), 0 = no point.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "unilips/core/camera.hpp"

namespace unilips::densify {

// CV_32FC1 image of camera.height x camera.width, metres, 0 = no data. A point lands in pixel
// (floor(u), floor(v)) (pixel centres at half-integer u, v, as core::Camera::project bounds
// them); several points in one pixel: the nearest wins (z-buffer). Points with depth <=
// min_depth_m (behind the camera), outside the image, or not finite are ignored. Throws
// std::invalid_argument when the camera has no size.
cv::Mat projectDepth(const std::vector<Eigen::Vector3f>& points_sensor, const core::Camera& camera,
                     double min_depth_m = 0.1);

}  // namespace unilips::densify

namespace unilips::densify {

// Ours: the occlusion test of §3.4 again in image space, over a sliding window instead of fixed
// bins: a pixel of depth d is cleared when some pixel within half_window_px (a (2h+1)^2 window)
// is nearer than d - (base_m + alpha d). A sparse foreground leaves gaps between its pixels
// through which a dense background shows; fixed bins let the background through wherever a bin
// holds no foreground point.
// With edge_half_px > 0 a pixel is also cleared when some pixel within edge_half_px is farther
// than d + (base_m + alpha d): the border of a foreground against a far background, where a
// camera calibration error of a few tenths of a degree or the time between scan and exposure
// moves the silhouette by a pixel or two, so the point may land on the background. Both rules
// read the image as given (one clearing does not feed the other). Returns the number of pixels
// cleared. depth: CV_32FC1, 0 = none; throws std::invalid_argument on another type.
std::size_t cullDepthImage(cv::Mat& depth, int half_window_px, double base_m, double alpha,
                           int edge_half_px = 0);

}  // namespace unilips::densify
