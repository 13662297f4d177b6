// detail::encodeGray16Png against an independent reader (OpenCV's libpng decoder) and the PNG
// specification's layout, with CRC-32s recomputed bit by bit here.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

#include "unilips/io/png_gray16.hpp"

namespace unilips::io {
namespace {

uint32_t bigEndian32(const uint8_t* p) {
  return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | p[3];
}

// CRC-32 of ISO 3309 / ITU-T V.42 (PNG's), one bit at a time.
uint32_t crc32Reference(const uint8_t* p, std::size_t n) {
  uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}

TEST(PngGray16, DecodesToTheSameSamplesWithAValidLayout) {
  // An odd width, the extreme samples and both bytes of each, and a view into a larger image
  // (rows not contiguous).
  cv::Mat big(41, 80, CV_16UC1);
  cv::randu(big, 0, 65536);
  cv::Mat image = big(cv::Rect(3, 2, 37, 33));
  image.at<uint16_t>(0, 0) = 0;
  image.at<uint16_t>(0, 1) = 65535;
  image.at<uint16_t>(0, 2) = 255;
  image.at<uint16_t>(0, 3) = 256;
  image.row(5).setTo(0);  // a run for the compressor
  const std::vector<uint8_t> png = detail::encodeGray16Png(image);

  const cv::Mat buffer(1, static_cast<int>(png.size()), CV_8UC1, const_cast<uint8_t*>(png.data()));
  const cv::Mat back = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::countNonZero(back != image), 0);

  const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(std::memcmp(png.data(), signature, 8), 0);
  std::vector<std::string> types;
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    const uint32_t n = bigEndian32(&png[at]);
    ASSERT_LE(at + 12 + n, png.size());
    types.emplace_back(reinterpret_cast<const char*>(&png[at + 4]), 4);
    EXPECT_EQ(bigEndian32(&png[at + 8 + n]), crc32Reference(&png[at + 4], 4 + n)) << types.back();
    if (types.back() == "IHDR") {
      ASSERT_EQ(n, 13u);
      EXPECT_EQ(bigEndian32(&png[at + 8]), 37u);   // width
      EXPECT_EQ(bigEndian32(&png[at + 12]), 33u);  // height
      EXPECT_EQ(png[at + 16], 16);                 // bit depth
      EXPECT_EQ(png[at + 17], 0);                  // greyscale
    }
    at += 12 + n;
  }
  EXPECT_EQ(at, png.size());
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
}

TEST(PngGray16, RejectsOtherImages) {
  EXPECT_THROW(detail::encodeGray16Png(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(detail::encodeGray16Png(cv::Mat(4, 4, CV_8UC1, cv::Scalar(1))),
               std::invalid_argument);
  EXPECT_THROW(detail::encodeGray16Png(cv::Mat(4, 4, CV_16UC3, cv::Scalar(1, 2, 3))),
               std::invalid_argument);
}

}  // namespace
}  // namespace unilips::io
