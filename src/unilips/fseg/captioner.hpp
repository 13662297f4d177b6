#pragma once
// Role 3, the candidate-word captioner (paper: BLIP, un-prompted, on the 1.5x crop). Its words
// become classes through the vocabulary's synonym table (Vocabulary::classesIn).
//
// TorchScript contract, forward(image: Tensor) -> str  or  forward(image: Tensor) -> List[str]
//   image   float32 [1, 3, H, W], RGB channel order, values 0..1, no mean/std normalisation,
//           any H, W >= 1 (the module resizes to its model's input)
//   return  a caption ("a red car parked on the street") or a list of words/phrases; case and
//           punctuation do not matter, words outside the synonym table are ignored.
#include <opencv2/core.hpp>
#include <string>

#include "unilips/fseg/script_module.hpp"

namespace unilips::fseg {

class Captioner {
 public:
  Captioner() = default;
  explicit Captioner(ScriptModule module) : module_(std::move(module)) {}

  // rgb: CV_8UC3, RGB order. The caption, or the returned words joined by ", ". Throws
  // ContractError when the module breaks the contract.
  std::string caption(const cv::Mat& rgb) const;
  const ScriptModule& module() const { return module_; }

 private:
  ScriptModule module_;
};

}  // namespace unilips::fseg
