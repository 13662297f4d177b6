#include "unilips/fseg/closed_set_segmenter.hpp"

#include "unilips/fseg/script_module_impl.hpp"

namespace unilips::fseg {

cv::Mat ClosedSetSegmenter::classIds(const cv::Mat& rgb) const {
  static constexpr const char* kRole = "closed-set segmenter";
  auto out = detail::tensorOutput(module_, kRole,
                                  detail::runForward(module_, kRole, {detail::imageTensor(rgb)}));
  torch::Tensor ids;
  if (out.is_floating_point() && out.dim() == 4 && out.size(0) == 1 && out.size(1) >= 1) {
    ids = out[0].argmax(0);
  } else if (!out.is_floating_point() && out.scalar_type() != torch::kBool &&
             (out.dim() == 2 || (out.dim() == 3 && out.size(0) == 1))) {
    ids = out.dim() == 3 ? out[0] : out;
  } else {
    detail::contractError(module_, kRole,
                          "expected float scores [1, C, H, W] or integer ids [1, H, W], got " +
                              detail::describe(out));
  }
  if (ids.size(0) != rgb.rows || ids.size(1) != rgb.cols)
    detail::contractError(module_, kRole,
                          "output is " + detail::describe(out) + " for an input of " +
                              std::to_string(rgb.rows) + " x " + std::to_string(rgb.cols));
  ids = ids.to(torch::kInt32).contiguous();
  if (ids.numel() > 0 && (ids.min().item<int32_t>() < 0 || ids.max().item<int32_t>() > 0xFFFF))
    detail::contractError(module_, kRole, "class ids outside 0..65535");
  return cv::Mat(rgb.rows, rgb.cols, CV_32SC1, ids.data_ptr<int32_t>()).clone();
}

cv::Mat ClosedSetSegmenter::toSemanticKitti(const cv::Mat& class_ids) const {
  CV_Assert(class_ids.type() == CV_32SC1);
  cv::Mat out(class_ids.size(), CV_16UC1);
  for (int r = 0; r < out.rows; ++r) {
    const int32_t* in = class_ids.ptr<int32_t>(r);
    uint16_t* o = out.ptr<uint16_t>(r);
    for (int c = 0; c < out.cols; ++c) o[c] = table_.map(static_cast<uint32_t>(in[c]));
  }
  return out;
}

}  // namespace unilips::fseg
