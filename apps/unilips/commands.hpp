#pragma once
// The CLI's commands, each a plain function over parsed options (main.cpp holds CLI11).
#include <filesystem>

#include "unilips/pipeline/run.hpp"
#include "unilips/scoring/evaluate.hpp"
#include "unilips/sim/simulator.hpp"

namespace unilips::app {

int runSimulate(const sim::SimConfig& config, const std::filesystem::path& out);
int runInfo(const std::filesystem::path& dir);
// `unilips demo`: simulate the default scene, run everything, print the metrics table and write
// the report (OUT/run/report/index.html).
int runDemo(const std::filesystem::path& out, int frames);
// `unilips report`: the pictures and index page of a finished run (input: the log; empty = the
// run.yaml's input).
int runReport(const std::filesystem::path& run_dir, const std::filesystem::path& input,
              const std::filesystem::path& report_dir);
int runRun(const std::filesystem::path& input, const std::filesystem::path& out,
           const pipeline::RunConfig& config);
// `unilips eval`: scores a prediction folder against a log's ground truth, prints the table and
// writes out_json (metrics.json-style keys) when not empty (eval_command.cpp).
int runEval(const std::filesystem::path& pred, const std::filesystem::path& gt,
            const scoring::EvalOptions& options, const std::filesystem::path& out_json);

}  // namespace unilips::app
