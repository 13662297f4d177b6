#pragma once
// Role 5, the text-prompted per-pixel scorer (paper: CLIPSeg on the full-resolution crop with
// the top-k shortlist as prompts). The prompts are given as rows of a precomputed text-embedding
// table (one row per vocabulary class; CLIPSeg takes CLIP text embeddings as its conditional
// input), so no tokenizer is needed at run time.
//
// TorchScript contract, forward(image: Tensor, text: Tensor) -> Tensor
//   image   float32 [1, 3, H, W], RGB channel order, values 0..1, no mean/std normalisation,
//           any H, W >= 1 (the module resizes for its model)
//   text    float32 [K, D], K >= 1 prompt embeddings (rows of the scorer's text-embedding table)
//   return  floating point [K, H, W] (or [1, K, H, W]) scores at the input's size, higher = more
//           likely; logits or probabilities (only the per-pixel argmax over K is used).
//
// Text-embedding file: as for the image-text scorer (image_text_scorer.hpp), [V, D].
#include <opencv2/core.hpp>

#include "unilips/fseg/script_module.hpp"

namespace unilips::fseg {

class PixelScorer {
 public:
  PixelScorer() = default;
  explicit PixelScorer(ScriptModule module) : module_(std::move(module)) {}

  // rgb: CV_8UC3, RGB order; text: CV_32FC1 K x D prompt embeddings. Returns CV_32SC1: per pixel
  // the row of `text` that scores highest (ties: the lower row). Throws ContractError when the
  // module breaks the contract.
  cv::Mat bestPrompt(const cv::Mat& rgb, const cv::Mat& text) const;
  const ScriptModule& module() const { return module_; }

 private:
  ScriptModule module_;
};

}  // namespace unilips::fseg
