#include "unilips/fseg/pixel_scorer.hpp"

#include "unilips/fseg/script_module_impl.hpp"

namespace unilips::fseg {

cv::Mat PixelScorer::bestPrompt(const cv::Mat& rgb, const cv::Mat& text) const {
  static constexpr const char* kRole = "per-pixel scorer";
  CV_Assert(text.type() == CV_32FC1 && text.rows >= 1);
  cv::Mat t = text.isContinuous() ? text : text.clone();
  const auto text_t = torch::from_blob(t.data, {t.rows, t.cols}, torch::kFloat32).clone();
  auto out = detail::tensorOutput(
      module_, kRole, detail::runForward(module_, kRole, {detail::imageTensor(rgb), text_t}));
  if (out.dim() == 4 && out.size(0) == 1) out = out[0];
  if (!out.is_floating_point() || out.dim() != 3 || out.size(0) != text.rows ||
      out.size(1) != rgb.rows || out.size(2) != rgb.cols)
    detail::contractError(module_, kRole,
                          "expected float scores [" + std::to_string(text.rows) + ", " +
                              std::to_string(rgb.rows) + ", " + std::to_string(rgb.cols) +
                              "], got " + detail::describe(out));
  const auto best = out.argmax(0).to(torch::kInt32).contiguous();
  return cv::Mat(rgb.rows, rgb.cols, CV_32SC1, best.data_ptr<int32_t>()).clone();
}

}  // namespace unilips::fseg
