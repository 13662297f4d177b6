#pragma once
// Moving actors of the scenes: vehicles in lanes, cyclists, pedestrians on sidewalks.
#include <random>

#include "unilips/sim/street_furniture.hpp"
#include "unilips/sim/world.hpp"

namespace unilips::sim {

// Urban: traffic on every street of the grid cells [lo_i, hi_i] x [lo_j, hi_j].
void addUrbanTraffic(World& world, const WorldConfig& config, int lo_i, int hi_i, int lo_j,
                     int hi_j, InstanceCounter& ids, std::mt19937_64& rng);
// Highway along +x from x0 to x1: lanes at the given lateral offsets (y, m) with headings.
void addHighwayTraffic(World& world, const WorldConfig& config, double x0, double x1,
                       InstanceCounter& ids, std::mt19937_64& rng);

}  // namespace unilips::sim
