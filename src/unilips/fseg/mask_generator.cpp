#include "unilips/fseg/mask_generator.hpp"

#include "unilips/fseg/script_module_impl.hpp"

namespace unilips::fseg {

std::vector<cv::Mat> MaskGenerator::generate(const cv::Mat& rgb) const {
  static constexpr const char* kRole = "mask generator";
  const auto out = detail::tensorOutput(
      module_, kRole, detail::runForward(module_, kRole, {detail::imageTensor(rgb)}));
  if (out.dim() != 3 || out.size(1) != rgb.rows || out.size(2) != rgb.cols)
    detail::contractError(module_, kRole,
                          "expected masks [M, " + std::to_string(rgb.rows) + ", " +
                              std::to_string(rgb.cols) + "], got " + detail::describe(out));
  if (out.scalar_type() != torch::kBool && out.scalar_type() != torch::kUInt8 &&
      out.scalar_type() != torch::kFloat32)
    detail::contractError(module_, kRole,
                          "expected bool, uint8 or float32 masks, got " + detail::describe(out));
  const auto inside = out.to(torch::kFloat32).gt(0.5f).to(torch::kUInt8).contiguous();
  std::vector<cv::Mat> masks;
  masks.reserve(static_cast<std::size_t>(inside.size(0)));
  for (int64_t m = 0; m < inside.size(0); ++m) {
    const auto t = inside[m].contiguous();
    masks.push_back(cv::Mat(rgb.rows, rgb.cols, CV_8UC1, t.data_ptr<uint8_t>()).clone());
  }
  return masks;
}

}  // namespace unilips::fseg
