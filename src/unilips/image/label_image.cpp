#include "unilips/image/label_image.hpp"

#include <stdexcept>

namespace unilips::image {

cv::Mat mapLabelImage(const cv::Mat& source, const core::LabelTable& table) {
  if (source.channels() != 1 || (source.depth() != CV_8U && source.depth() != CV_16U))
    throw std::invalid_argument("label image: expected single-channel 8- or 16-bit class ids");
  cv::Mat out(source.size(), CV_16UC1);
  for (int r = 0; r < source.rows; ++r) {
    uint16_t* o = out.ptr<uint16_t>(r);
    if (source.depth() == CV_8U) {
      const uint8_t* s = source.ptr<uint8_t>(r);
      for (int c = 0; c < source.cols; ++c) o[c] = table.map(s[c]);
    } else {
      const uint16_t* s = source.ptr<uint16_t>(r);
      for (int c = 0; c < source.cols; ++c) o[c] = table.map(s[c]);
    }
  }
  return out;
}

}  // namespace unilips::image
