#include "unilips/sim/traffic.hpp"

#include <cmath>

#include "unilips/core/labels.hpp"

namespace unilips::sim {
namespace lbl = core::label;
namespace {

double uni(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

// Fills one lane (a straight line) with actors that all share the lane's speed, so they never
// run into each other; spacing at least min_gap_m.
void fillLane(World& world, const Eigen::Vector2d& start, double heading, double length,
              double speed, double count, double min_gap_m, uint16_t label_or_mix,
              InstanceCounter& ids, std::mt19937_64& rng, double sway = 0.003) {
  const int n = static_cast<int>(count + uni(rng, 0, 1));
  double s = uni(rng, 0, min_gap_m);
  for (int k = 0; k < n && s < length - 5; ++k) {
    uint16_t label = label_or_mix;
    if (label == 0) label = uni(rng, 0, 1) < 0.15 ? lbl::kTruck : lbl::kCar;
    Trajectory tr;
    tr.path = Path::line(start, heading, length);
    tr.s0_m = s;
    tr.speed_m_s = speed;
    tr.speed_wave_m_s = 0;  // a shared lane speed keeps the spacing
    tr.sway_rad = sway;
    tr.sway_period_s = uni(rng, 1.0, 3.0);
    tr.t_end_s = (length - s) / speed;
    world.actors.push_back(makeActor(ids.take(), label, tr, rng));
    s += min_gap_m + uni(rng, 0, 2.5 * min_gap_m);
  }
}

}  // namespace

void addUrbanTraffic(World& world, const WorldConfig& c, int lo_i, int hi_i, int lo_j, int hi_j,
                     InstanceCounter& ids, std::mt19937_64& rng) {
  const double B = c.block_m, d = c.traffic_density;
  for (int axis = 0; axis < 2; ++axis) {
    const int lo = axis == 0 ? lo_j : lo_i, hi = axis == 0 ? hi_j : hi_i;
    const double a0 = (axis == 0 ? lo_i : lo_j) * B, a1 = (axis == 0 ? hi_i : hi_j) * B;
    const double len = a1 - a0;
    for (int k = lo; k <= hi; ++k) {
      const double fixed = k * B;
      for (int dir = -1; dir <= 1; dir += 2) {
        // Travel direction +axis (dir = 1) drives at offset -o (right-hand traffic).
        const double heading = (axis == 0 ? 0.0 : M_PI / 2) + (dir < 0 ? M_PI : 0.0);
        const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
        const Eigen::Vector2d right(along.y(), -along.x());
        const Eigen::Vector2d axis_start = axis == 0 ? Eigen::Vector2d(dir > 0 ? a0 : a1, fixed)
                                                     : Eigen::Vector2d(fixed, dir > 0 ? a0 : a1);
        // Vehicles in the outer lane (the ego drives the inner one), cyclists at its edge.
        fillLane(world, axis_start + right * 4.9, heading, len, uni(rng, 6, 12), d * len / 110, 12,
                 0, ids, rng);
        fillLane(world, axis_start + right * 6.55, heading, len, uni(rng, 3.5, 6), d * len / 200, 8,
                 lbl::kBicyclist, ids, rng, 0.02);
        // Pedestrians on both sidewalks, in both directions, at their own pace.
        for (double side : {-1.0, 1.0}) {
          const int n = static_cast<int>(d * len / 45 + uni(rng, 0, 1));
          const double offset = side * uni(rng, 9.9, 10.9);
          for (int p = 0; p < n; ++p) {
            Trajectory tr;
            tr.path = Path::line(axis_start - right * offset, heading, len);
            tr.s0_m = uni(rng, 0, len - 10);
            tr.speed_m_s = uni(rng, 1.0, 1.7);
            tr.speed_wave_m_s = 0.15;
            tr.wave_period_s = uni(rng, 0.9, 1.2);  // gait
            tr.z_m = 0.15;                          // on the sidewalk
            tr.sway_rad = 0.03;
            tr.sway_period_s = tr.wave_period_s;
            tr.t_end_s = (len - tr.s0_m) / tr.speed_m_s;
            world.actors.push_back(makeActor(ids.take(), lbl::kPerson, tr, rng));
          }
        }
      }
    }
  }
}

void addHighwayTraffic(World& world, const WorldConfig& c, double x0, double x1,
                       InstanceCounter& ids, std::mt19937_64& rng) {
  const double len = x1 - x0, d = c.traffic_density;
  // Three 3.75 m lanes per direction; the ego uses the middle lane heading +x.
  for (int lane = 0; lane < 3; ++lane) {
    const double y = -(lane + 0.5) * 3.75;
    if (lane != 1)
      fillLane(world, {x0, y}, 0.0, len, uni(rng, 20, 34), d * len / 120, 25, 0, ids, rng);
    fillLane(world, {x1, -y}, M_PI, len, uni(rng, 22, 34), d * len / 110, 25, 0, ids, rng);
  }
}

}  // namespace unilips::sim
