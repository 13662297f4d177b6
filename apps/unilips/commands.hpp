#pragma once
// The CLI's commands, each a plain function over parsed options (main.cpp holds CLI11).
#include <filesystem>

#include "unilips/pipeline/run.hpp"
#include "unilips/sim/simulator.hpp"

namespace unilips::app {

int runSimulate(const sim::SimConfig& config, const std::filesystem::path& out);
int runInfo(const std::filesystem::path& dir);
int runDemo(const std::filesystem::path& out, int frames);
int runRun(const std::filesystem::path& input, const std::filesystem::path& out,
           const pipeline::RunConfig& config);

}  // namespace unilips::app
