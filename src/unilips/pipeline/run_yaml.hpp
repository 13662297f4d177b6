#pragma once
// run.yaml: the resolved configuration of a run (the keys of config/default.yaml), with the
// input path and version, so that a run can be reproduced from its own folder.
#include <filesystem>
#include <string>

#include "unilips/pipeline/run.hpp"

namespace unilips::pipeline {

std::string runYaml(const std::filesystem::path& input, const RunConfig& config);

}  // namespace unilips::pipeline
