#pragma once
// Internal to the io module (image_png.cpp): 16-bit greyscale PNG files (KITTI depth maps,
// SemanticKITTI label images) encoded with libdeflate, about a third faster than OpenCV's
// encoder and a quarter smaller on dense depth maps. Any PNG reader decodes them.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace unilips::io::detail {

// The PNG file of a non-empty CV_16UC1 image: no row filter, one IDAT chunk. Throws
// std::invalid_argument on another type and std::runtime_error when compression fails.
std::vector<uint8_t> encodeGray16Png(const cv::Mat& image);

}  // namespace unilips::io::detail
