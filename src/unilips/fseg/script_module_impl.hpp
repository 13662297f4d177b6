#pragma once
// Private to fseg's .cpp files: the LibTorch side of ScriptModule and the image <-> tensor
// conversions every role shares.
#include <torch/script.h>

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "unilips/fseg/script_module.hpp"

namespace unilips::fseg {

struct ScriptModule::Impl {
  torch::jit::Module module;
  std::string origin;
};

namespace detail {

// rgb: CV_8UC3 in RGB order -> float32 [1, 3, H, W], values 0..1.
torch::Tensor imageTensor(const cv::Mat& rgb);
// Runs forward() in inference mode; c10 errors and a missing module become ContractError
// naming `role`.
c10::IValue runForward(const ScriptModule& m, const char* role, std::vector<c10::IValue> inputs);
// Throws ContractError "<role> (<origin>): <problem>".
[[noreturn]] void contractError(const ScriptModule& m, const char* role,
                                const std::string& problem);
// Tensor output of `role`, or a ContractError when the output is not a tensor.
torch::Tensor tensorOutput(const ScriptModule& m, const char* role, const c10::IValue& out);
// "[2, 3, 4] Float" for messages.
std::string describe(const torch::Tensor& t);

}  // namespace detail
}  // namespace unilips::fseg
