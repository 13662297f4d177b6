#pragma once
// PNG images (libdeflate and libpng, not OpenCV's codecs), written atomically:
//  - depth maps in the KITTI depth format: uint16 = round(depth_m * 256), 0 = no depth, so the
//    resolution is 1/256 m and the range 0..255.996 m (larger depths clamp to 65535);
//  - label images: uint16 single channel holding SemanticKITTI semantic ids;
//  - colour images: 8-bit BGR (OpenCV order).
#include <filesystem>
#include <opencv2/core.hpp>

namespace unilips::io {

// depth_m: CV_32FC1 metres; values <= 0 or non-finite mean "no depth" and are stored as 0.
// Throws std::invalid_argument on another type.
void writeDepthPng(const std::filesystem::path& path, const cv::Mat& depth_m);
// Returns CV_32FC1 metres, 0 = no depth. Throws InputError when the file is missing, is not a
// PNG file, cannot be decoded or is not 16-bit greyscale.
cv::Mat readDepthPng(const std::filesystem::path& path);

// labels: CV_16UC1 SemanticKITTI ids. Throws std::invalid_argument on another type.
void writeLabelPng(const std::filesystem::path& path, const cv::Mat& labels);
// Returns CV_16UC1; throws InputError like readDepthPng.
cv::Mat readLabelPng(const std::filesystem::path& path);

// bgr: CV_8UC3 (or CV_8UC1 grey). Throws std::invalid_argument on another type.
void writeRgbPng(const std::filesystem::path& path, const cv::Mat& bgr);
// Any PNG image (every colour type and bit depth), returned as CV_8UC3 BGR: grey repeated in the
// three channels, 16-bit samples cut to their high byte, alpha ignored (as OpenCV reads colour);
// throws InputError when missing, not a PNG file or broken.
cv::Mat readColorImage(const std::filesystem::path& path);

// A greyscale PNG's samples as stored (label maps): CV_16UC1 for 16-bit files, CV_8UC1 for the
// others (1-, 2- and 4-bit samples keep their values). Throws InputError when missing, not a
// PNG file, broken, or a colour or palette image.
cv::Mat readGreyPng(const std::filesystem::path& path);

}  // namespace unilips::io
