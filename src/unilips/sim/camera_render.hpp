#pragma once
// Renders one camera image set by casting a ray through every pixel centre: shaded RGB and the
// exact ground truth (SemanticKITTI label, instance id, depth along the optical axis).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "unilips/core/camera.hpp"
#include "unilips/sim/raycaster.hpp"

namespace unilips::sim {

struct CameraImages {
  cv::Mat rgb;        // CV_8UC3, BGR
  cv::Mat labels;     // CV_16U SemanticKITTI ids, 0 = sky / nothing
  cv::Mat instances;  // CV_16U instance ids, 0 = none
  cv::Mat depth;      // CV_32F metres along the optical axis (P row 3), 0 = none
};

// T_world_cam maps camera-frame points to the world; the caster must be set to the capture time.
CameraImages renderCamera(const RayCaster& caster, const core::Camera& camera,
                          const Eigen::Isometry3d& T_world_cam, float max_depth_m);

}  // namespace unilips::sim
