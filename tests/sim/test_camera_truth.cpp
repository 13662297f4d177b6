// The camera's ground-truth depth agrees with the LiDAR points that project onto it.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim_fixture.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/sim/camera_render.hpp"

using namespace unilips;
using sim::testing::SimFixture;

TEST(CameraTruth, DepthImageAgreesWithVisibleLidarPoints) {
  auto& f = SimFixture::get();
  const int frame = 4;
  const double t0 = frame / f.lidar.rate_hz, tc = t0 + 0.05 + f.config.camera_lag_s;
  const sim::Sweep s = f.sweep(frame);
  const core::Camera cam = sim::perturbedCamera(sim::rigCamera(), f.config.world.seed,
                                                f.config.calib_error_deg, f.config.calib_error_m);
  f.caster->setTime(tc);
  const Eigen::Isometry3d T_world_cam = f.T_world_lidar(tc) * cam.T_cam_lidar.inverse();
  const sim::CameraImages img = sim::renderCamera(*f.caster, cam, T_world_cam, f.lidar.max_range_m);
  // Static points, moved to the camera's capture pose through the world.
  const Eigen::Isometry3d T_lidarc_world = f.T_world_lidar(tc).inverse();
  std::vector<double> errors;
  int label_agree = 0;
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    const uint16_t sem = core::semanticOf(s.labels[i]);
    if (core::isMoving(sem)) continue;
    const Eigen::Vector3d p_world =
        f.T_world_lidar(t0 + s.cloud.time_s[i]) * s.cloud.xyz[i].cast<double>();
    const auto px = cam.project(T_lidarc_world * p_world);
    if (!px) continue;
    const int u = static_cast<int>(px->u), v = static_cast<int>(px->v);
    const float d = img.depth.at<float>(v, u);
    if (d <= 0) continue;
    if (std::abs(d - px->depth) > 0.5) continue;  // occluded from the camera or a border pixel
    errors.push_back(std::abs(d - px->depth));
    if (img.labels.at<uint16_t>(v, u) == sem) ++label_agree;
  }
  ASSERT_GT(errors.size(), 5000u);
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2], p90 = errors[errors.size() * 9 / 10];
  // Range noise 2 cm (1 sigma) plus sub-pixel projection on sloped surfaces.
  EXPECT_LT(median, 0.03);
  EXPECT_LT(p90, 0.12);
  EXPECT_GT(label_agree, 0.95 * errors.size());
}
