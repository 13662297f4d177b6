#include "unilips/sim/camera_render.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "unilips/sim/random.hpp"

namespace unilips::sim {
namespace {

constexpr uint8_t kCarPaintMaterial = 10;

// Vehicles come in the usual paint colours, one per instance.
Eigen::Vector3f carPaint(uint16_t instance) {
  static const Eigen::Vector3f kPalette[] = {
      {0.85f, 0.85f, 0.85f}, {0.1f, 0.1f, 0.1f},    {0.5f, 0.5f, 0.52f}, {0.6f, 0.08f, 0.08f},
      {0.1f, 0.2f, 0.5f},    {0.75f, 0.75f, 0.78f}, {0.2f, 0.35f, 0.2f}, {0.8f, 0.7f, 0.3f}};
  return kPalette[mix64(instance) % 8];
}

}  // namespace

CameraImages renderCamera(const RayCaster& caster, const core::Camera& camera,
                          const Eigen::Isometry3d& T_world_cam, float max_depth_m) {
  CameraImages img;
  img.rgb.create(camera.height, camera.width, CV_8UC3);
  img.labels = cv::Mat::zeros(camera.height, camera.width, CV_16U);
  img.instances = cv::Mat::zeros(camera.height, camera.width, CV_16U);
  img.depth = cv::Mat::zeros(camera.height, camera.width, CV_32F);
  const Eigen::Matrix3d R = T_world_cam.rotation();
  const Eigen::Vector3f origin = (T_world_cam * camera.opticalCentre()).cast<float>();
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  const Eigen::Vector3f sun = Eigen::Vector3f(0.4f, 0.3f, 0.86f).normalized();
  const double d_third = camera.P(2, 3);
  tbb::parallel_for(0, camera.height, [&](int v) {
    auto* rgb = img.rgb.ptr<cv::Vec3b>(v);
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3f dir = (R * camera.rayThrough(u + 0.5, v + 0.5)).cast<float>();
      const auto hit = caster.cast(origin, dir, 0.1f, max_depth_m);
      if (!hit) {  // sky: light blue, brighter towards the horizon
        const float k = std::clamp(static_cast<float>(v) / camera.height, 0.f, 1.f);
        rgb[u] = cv::Vec3b(static_cast<uint8_t>(235 - 40 * (1 - k)),
                           static_cast<uint8_t>(205 - 30 * (1 - k)),
                           static_cast<uint8_t>(170 - 40 * (1 - k)));
        continue;
      }
      const Eigen::Vector3d p_world = (origin + dir * hit->range_m).cast<double>();
      const double depth = (T_cam_world * p_world).z() + d_third;
      const Material& mat = materials()[hit->tag.material];
      Eigen::Vector3f albedo = mat.rgb;
      if (hit->tag.material == kCarPaintMaterial) albedo = carPaint(hit->tag.instance);
      // Per-surface tint so neighbouring objects of one class stay distinguishable.
      CounterRng tint(hit->tag.instance, hit->tag.label, 7);
      const float shade = 0.35f + 0.65f * std::max(0.f, hit->normal.dot(sun));
      const float j = 0.85f + 0.3f * static_cast<float>(tint.uniform());
      auto channel = [&](float a) {
        return static_cast<uint8_t>(std::clamp(255.f * a * shade * j, 0.f, 255.f));
      };
      rgb[u] = cv::Vec3b(channel(albedo.z()), channel(albedo.y()), channel(albedo.x()));
      img.labels.at<uint16_t>(v, u) = hit->tag.label;
      img.instances.at<uint16_t>(v, u) = hit->tag.instance;
      img.depth.at<float>(v, u) = static_cast<float>(depth);
    }
  });
  return img;
}

}  // namespace unilips::sim
