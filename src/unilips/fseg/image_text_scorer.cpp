#include "unilips/fseg/image_text_scorer.hpp"

#include "unilips/fseg/script_module_impl.hpp"

namespace unilips::fseg {

std::vector<float> ImageTextScorer::embed(const cv::Mat& rgb) const {
  static constexpr const char* kRole = "image-text scorer";
  auto out = detail::tensorOutput(module_, kRole,
                                  detail::runForward(module_, kRole, {detail::imageTensor(rgb)}));
  if (!out.is_floating_point() || !(out.dim() == 1 || (out.dim() == 2 && out.size(0) == 1)) ||
      out.numel() == 0)
    detail::contractError(module_, kRole,
                          "expected a float embedding [1, D] or [D], got " + detail::describe(out));
  out = out.reshape({-1}).to(torch::kFloat32).contiguous();
  const float* p = out.data_ptr<float>();
  return std::vector<float>(p, p + out.numel());
}

}  // namespace unilips::fseg
