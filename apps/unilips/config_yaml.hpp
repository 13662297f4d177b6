#pragma once
// Reads the `simulate:` section of a unilips YAML config (config/default.yaml documents every
// key) into a SimConfig. Unknown keys and wrong types are errors naming the file and the key.
#include <filesystem>

#include "unilips/sim/simulator.hpp"

namespace unilips::app {

void loadSimConfig(const std::filesystem::path& file, sim::SimConfig& config);

}  // namespace unilips::app
