#include "unilips/sim/lidar.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/sim/random.hpp"

namespace unilips::sim {
namespace {

std::vector<float> linspace(float a, float b, int n) {
  std::vector<float> v(n);
  for (int i = 0; i < n; ++i) v[i] = a + (b - a) * i / (n - 1);
  return v;
}

struct ColumnPoints {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<float> intensity;
  std::vector<uint32_t> labels;
};

// True when the ray from the sensor origin along d (unit) meets one of the boxes (slab test).
bool hitsEgoBody(const std::vector<Eigen::AlignedBox3f>& boxes, const Eigen::Vector3f& d) {
  for (const auto& b : boxes) {
    float t0 = 0, t1 = 1e9f;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-9f) {
        if (b.min()[k] > 0 || b.max()[k] < 0) t1 = -1;
        continue;
      }
      float a = b.min()[k] / d[k], c = b.max()[k] / d[k];
      if (a > c) std::swap(a, c);
      t0 = std::max(t0, a);
      t1 = std::min(t1, c);
    }
    if (t0 <= t1) return true;
  }
  return false;
}

}  // namespace

LidarConfig lidarPreset(const std::string& name) {
  LidarConfig c;
  c.name = name;
  if (name == "hdl64") {
    // Two laser blocks: the upper 32 at about 1/3 deg spacing, the lower 32 at about 1/2 deg.
    c.elevations_deg = linspace(2.0f, -8.33f, 32);
    const auto lower = linspace(-8.83f, -24.9f, 32);
    c.elevations_deg.insert(c.elevations_deg.end(), lower.begin(), lower.end());
    // KITTI's sensor sits 0.3 m above the roof of a 4.8 m x 1.8 m car.
    c.ego_body = {Eigen::AlignedBox3f(Eigen::Vector3f(-0.7f, -0.7f, -1.73f),
                                      Eigen::Vector3f(0.5f, 0.7f, -0.32f)),
                  Eigen::AlignedBox3f(Eigen::Vector3f(-2.9f, -0.92f, -1.73f),
                                      Eigen::Vector3f(1.9f, 0.92f, -0.88f))};
  } else if (name == "longrange") {
    // 128 beams, dense near the horizon (0.1 deg over -4..+4) where far targets are.
    c.elevations_deg = linspace(15.f, 4.1f, 20);
    const auto mid = linspace(4.f, -4.f, 81);
    const auto low = linspace(-4.3f, -25.f, 27);
    c.elevations_deg.insert(c.elevations_deg.end(), mid.begin(), mid.end());
    c.elevations_deg.insert(c.elevations_deg.end(), low.begin(), low.end());
    c.columns = 1800;
    c.max_range_m = 250.f;
    c.far_dropout = 0.35f;
  } else {
    throw std::invalid_argument("unknown LiDAR preset '" + name +
                                "' (expected hdl64 or longrange)");
  }
  return c;
}

double columnAzimuth(const LidarConfig& lidar, int column) {
  return M_PI - 2.0 * M_PI * (column + 0.5) / lidar.columns;
}

double columnTime(const LidarConfig& lidar, int column) {
  return (column + 0.5) / lidar.columns / lidar.rate_hz;
}

Sweep simulateSweep(const World& world, RayCaster& caster, const LidarConfig& lidar,
                    const Eigen::Isometry3d& T_body_lidar, double t_start, uint64_t seed) {
  const int beams = static_cast<int>(lidar.elevations_deg.size());
  std::vector<ColumnPoints> columns(lidar.columns);
  std::vector<float> cos_el(beams), sin_el(beams);
  for (int b = 0; b < beams; ++b) {
    const double el = lidar.elevations_deg[b] * M_PI / 180.0;
    cos_el[b] = static_cast<float>(std::cos(el));
    sin_el[b] = static_cast<float>(std::sin(el));
  }
  const int slices = std::max(1, std::min(lidar.time_slices, lidar.columns));
  for (int s = 0; s < slices; ++s) {
    const int c0 = s * lidar.columns / slices, c1 = (s + 1) * lidar.columns / slices;
    // Actors at the slice's mid time; within a slice they move by speed * 0.14 ms.
    const double ts = t_start + 0.5 * (columnTime(lidar, c0) + columnTime(lidar, c1 - 1));
    caster.setTime(ts, (world.ego.pose(ts) * T_body_lidar).translation(), lidar.max_range_m);
    tbb::parallel_for(c0, c1, [&](int c) {
      const double t = columnTime(lidar, c);
      const Eigen::Isometry3f T_world_lidar =
          (world.ego.pose(t_start + t) * T_body_lidar).cast<float>();
      const double az = columnAzimuth(lidar, c);
      const float ca = static_cast<float>(std::cos(az)), sa = static_cast<float>(std::sin(az));
      ColumnPoints& out = columns[c];
      for (int b = 0; b < beams; ++b) {
        CounterRng rng(seed, static_cast<uint64_t>(c), static_cast<uint64_t>(b));
        const Eigen::Vector3f d_lidar(cos_el[b] * ca, cos_el[b] * sa, sin_el[b]);
        if (hitsEgoBody(lidar.ego_body, d_lidar)) continue;
        const Eigen::Vector3f d_world = T_world_lidar.linear() * d_lidar;
        const auto hit =
            caster.cast(T_world_lidar.translation(), d_world, lidar.min_range_m, lidar.max_range_m);
        if (!hit) continue;
        const float refl = materials()[hit->tag.material].reflectivity;
        const float cos_inc = std::abs(hit->normal.dot(d_world));
        const float rr = hit->range_m / lidar.max_range_m;
        const double p_drop = lidar.dropout + lidar.far_dropout * rr * rr * (1.f - refl) +
                              0.3 * std::pow(1.0 - cos_inc, 6);
        if (rng.uniform() < p_drop) continue;
        const float r = hit->range_m + lidar.range_noise_m * static_cast<float>(rng.normal());
        if (r < lidar.min_range_m || r > lidar.max_range_m) continue;
        const float intensity = std::clamp(
            refl * (0.35f + 0.65f * cos_inc) * (1.f + 0.05f * static_cast<float>(rng.normal())),
            0.f, 1.f);
        out.xyz.push_back(d_lidar * r);
        out.intensity.push_back(intensity);
        out.labels.push_back(core::makeLabel(hit->tag.label, hit->tag.instance));
      }
    });
  }
  Sweep sweep;
  std::size_t n = 0;
  for (const auto& c : columns) n += c.xyz.size();
  sweep.cloud.reserve(n);
  sweep.labels.reserve(n);
  for (int c = 0; c < lidar.columns; ++c) {
    const float t = static_cast<float>(columnTime(lidar, c));
    for (std::size_t k = 0; k < columns[c].xyz.size(); ++k)
      sweep.cloud.push_back(columns[c].xyz[k], columns[c].intensity[k], t);
    sweep.labels.insert(sweep.labels.end(), columns[c].labels.begin(), columns[c].labels.end());
  }
  return sweep;
}

}  // namespace unilips::sim
