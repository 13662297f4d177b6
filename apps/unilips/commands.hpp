#pragma once
// The CLI's commands, each a plain function over parsed options (main.cpp holds CLI11).
#include <filesystem>

#include "unilips/pipeline/run.hpp"
#include "unilips/scoring/evaluate.hpp"
#include "unilips/sim/simulator.hpp"

namespace unilips::app {

int runSimulate(const sim::SimConfig& config, const std::filesystem::path& out);
int runInfo(const std::filesystem::path& dir);
int runDemo(const std::filesystem::path& out, int frames);
int runRun(const std::filesystem::path& input, const std::filesystem::path& out,
           const pipeline::RunConfig& config);
// `unilips eval`: scores a prediction folder against a log's ground truth, prints the table and
// writes out_json (metrics.json-style keys) when not empty (eval_command.cpp).
int runEval(const std::filesystem::path& pred, const std::filesystem::path& gt,
            const scoring::EvalOptions& options, const std::filesystem::path& out_json);


}  // namespace unilips::app
