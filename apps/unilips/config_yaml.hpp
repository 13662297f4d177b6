#pragma once
// Reads sections of a unilips YAML config (config/default.yaml documents every key): `simulate:`
// into a SimConfig; `labels2d:`, `fseg:` and `lifting:` into a RunConfig (relative paths are taken
// from the config file's folder). Unknown keys and wrong types are errors naming the file and key.
#include <filesystem>

#include "unilips/pipeline/run.hpp"
#include "unilips/sim/simulator.hpp"

namespace unilips::app {

void loadSimConfig(const std::filesystem::path& file, sim::SimConfig& config);
void loadRunConfig(const std::filesystem::path& file, pipeline::RunConfig& config);

}  // namespace unilips::app
