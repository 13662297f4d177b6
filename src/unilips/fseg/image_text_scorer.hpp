#pragma once
// Role 4, the image-text scorer (paper: CLIP, re-ranking a mask's candidates on the tight crop).
// The text side is precomputed: a table of text embeddings, one row per vocabulary class
// (docs/fseg.md says how to compute it); the ensemble scores a crop against the candidates' rows
// by cosine similarity (rerank.hpp).
//
// TorchScript contract, forward(image: Tensor) -> Tensor
//   image   float32 [1, 3, H, W], RGB channel order, values 0..1, no mean/std normalisation,
//           any H, W >= 1 (the module resizes and normalises for its model)
//   return  float32 [1, D] or [D]: the image embedding, in the space of the text embeddings
//           (normalisation optional: the ensemble uses cosine similarity)
//
// Text-embedding file: a float32 tensor [V, D] written by torch.save(tensor, path) in Python or
// torch::pickle_save in C++, V = vocabulary size, row i = vocabulary class i.
#include <opencv2/core.hpp>
#include <vector>

#include "unilips/fseg/script_module.hpp"

namespace unilips::fseg {

class ImageTextScorer {
 public:
  ImageTextScorer() = default;
  explicit ImageTextScorer(ScriptModule module) : module_(std::move(module)) {}

  // rgb: CV_8UC3, RGB order. The image embedding (length D). Throws ContractError when the
  // module breaks the contract.
  std::vector<float> embed(const cv::Mat& rgb) const;
  const ScriptModule& module() const { return module_; }

 private:
  ScriptModule module_;
};

}  // namespace unilips::fseg
