#include "unilips/io/image_png.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/png_codec.hpp"

namespace unilips::io {
namespace fs = std::filesystem;

namespace {

void requireType(const fs::path& path, const cv::Mat& m, int type, const char* what) {
  if (m.empty() || m.type() != type) {
    throw std::invalid_argument(path.string() + ": expected a non-empty " + what + " image");
  }
}

void writePng(const fs::path& path, const cv::Mat& image) {
  const std::vector<uint8_t> png = detail::encodePng(image);
  writeFileAtomic(path, png.data(), png.size());
}

cv::Mat decode(const fs::path& path, const std::string& bytes, detail::PngPixels pixels) {
  try {
    return detail::decodePng(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), pixels);
  } catch (const std::runtime_error& e) {
    throw InputError(path, e.what());
  }
}

cv::Mat decode(const fs::path& path, detail::PngPixels pixels) {
  return decode(path, readFileBytes(path), pixels);
}

cv::Mat decode16(const fs::path& path) {
  const std::string bytes = readFileBytes(path);
  const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
  const std::string kind = detail::describePng(data, bytes.size());
  if (!kind.empty() && !detail::isGrey16(data, bytes.size()))
    throw InputError(path, "not a 16-bit single-channel PNG (" + kind + ")");
  return decode(path, bytes, detail::PngPixels::samples);
}

}  // namespace

void writeDepthPng(const fs::path& path, const cv::Mat& depth_m) {
  requireType(path, depth_m, CV_32FC1, "CV_32FC1 depth");
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* src = depth_m.ptr<float>(r);
    uint16_t* dst = out.ptr<uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const float d = src[c];
      if (!std::isfinite(d) || d <= 0.0f) {
        dst[c] = 0;
        continue;
      }
      const double q = std::round(static_cast<double>(d) * 256.0);
      dst[c] = static_cast<uint16_t>(q > 65535.0 ? 65535.0 : q);  // < 1/512 m rounds to "none"
    }
  }
  writePng(path, out);
}

cv::Mat readDepthPng(const fs::path& path) {
  cv::Mat depth;
  decode16(path).convertTo(depth, CV_32FC1, 1.0 / 256.0);
  return depth;
}

void writeLabelPng(const fs::path& path, const cv::Mat& labels) {
  requireType(path, labels, CV_16UC1, "CV_16UC1 label");
  writePng(path, labels);
}

cv::Mat readLabelPng(const fs::path& path) {
  return decode16(path);
}

void writeRgbPng(const fs::path& path, const cv::Mat& bgr) {
  if (bgr.empty() || (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1)) {
    throw std::invalid_argument(path.string() + ": expected a non-empty CV_8UC3 or CV_8UC1 image");
  }
  writePng(path, bgr);
}

cv::Mat readGreyPng(const fs::path& path) {
  return decode(path, detail::PngPixels::samples);
}

cv::Mat readColorImage(const fs::path& path) {
  return decode(path, detail::PngPixels::bgr8);
}

}  // namespace unilips::io
