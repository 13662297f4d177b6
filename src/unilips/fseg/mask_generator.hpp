#pragma once
// Role 1, the mask generator (paper: SAM2 in automatic mask mode, on a downsampled frame).
//
// TorchScript contract, forward(image: Tensor) -> Tensor
//   image   float32 [1, 3, h, w], RGB channel order, values 0..1, no mean/std normalisation
//           (the module does its model's own pre-processing and resizing)
//   return  [M, h, w] bool, uint8 or float32, M >= 0 masks at the input's size: a pixel is
//           inside mask m when its value is > 0.5. Masks may overlap (the ensemble resolves
//           overlaps: the smaller mask wins) and need not cover the image.
#include <opencv2/core.hpp>
#include <vector>

#include "unilips/fseg/script_module.hpp"

namespace unilips::fseg {

class MaskGenerator {
 public:
  MaskGenerator() = default;
  explicit MaskGenerator(ScriptModule module) : module_(std::move(module)) {}

  // rgb: CV_8UC3, RGB order. Returns CV_8UC1 masks (1 inside, 0 outside) of rgb's size. Throws
  // ContractError when the module breaks the contract.
  std::vector<cv::Mat> generate(const cv::Mat& rgb) const;
  const ScriptModule& module() const { return module_; }

 private:
  ScriptModule module_;
};

}  // namespace unilips::fseg
