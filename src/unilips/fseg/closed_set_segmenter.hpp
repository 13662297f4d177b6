#pragma once
// Role 2, a closed-set segmenter (paper: OneFormer trained on COCO, ADE20K or Cityscapes), with
// the label table that maps its class ids to SemanticKITTI (config/label_tables/*.yaml).
//
// TorchScript contract, forward(image: Tensor) -> Tensor
//   image   float32 [1, 3, H, W], RGB channel order, values 0..1, no mean/std normalisation,
//           the full-resolution frame
//   return  either per-class scores: floating point [1, C, H, W] (logits or probabilities; the
//           class of a pixel is the argmax over C, ties to the lower class), or class ids:
//           integer [1, H, W] or [H, W]. Same H, W as the input. Class ids are the label
//           table's source ids (0..65535); ids absent from the table take its fallback.
#include <opencv2/core.hpp>

#include "unilips/core/label_table.hpp"
#include "unilips/fseg/script_module.hpp"

namespace unilips::fseg {

class ClosedSetSegmenter {
 public:
  ClosedSetSegmenter() = default;
  ClosedSetSegmenter(ScriptModule module, core::LabelTable table)
      : module_(std::move(module)), table_(std::move(table)) {}

  // rgb: CV_8UC3, RGB order. Returns CV_32SC1 class ids in the segmenter's own label space.
  // Throws ContractError when the module breaks the contract.
  cv::Mat classIds(const cv::Mat& rgb) const;
  // Class ids -> CV_16UC1 SemanticKITTI ids through the label table.
  cv::Mat toSemanticKitti(const cv::Mat& class_ids) const;

  const core::LabelTable& table() const { return table_; }
  const ScriptModule& module() const { return module_; }

 private:
  ScriptModule module_;
  core::LabelTable table_;
};

}  // namespace unilips::fseg
