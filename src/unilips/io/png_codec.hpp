#pragma once
// Internal to the io module (image_png.cpp): PNG files without OpenCV's image codecs, whose
// shared libraries (GDAL, poppler and 140 others) cost every start of the program about 0.17 s.
//  - encodePng: greyscale (8 / 16 bit) and colour (8-bit) images encoded with libdeflate, about
//    a third faster than OpenCV's encoder and a quarter smaller on dense depth maps;
//  - decodePng: any PNG (ISO/IEC 15948: every colour type, bit depth and interlacing), as sample
//    values (labels, depths) or as an 8-bit BGR picture: the common files inflated by
//    libdeflate, the others through libpng.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace unilips::io::detail {

// The PNG file of a non-empty CV_8UC1 or CV_16UC1 (greyscale) or CV_8UC3 (BGR, stored as RGB)
// image: no row filter, one IDAT chunk. Throws std::invalid_argument on another type and
// std::runtime_error when compression fails.
std::vector<uint8_t> encodePng(const cv::Mat& image);

enum class PngPixels {
  // Greyscale files only, each sample as stored: CV_16UC1 for 16-bit files, CV_8UC1 for the
  // others (1-, 2- and 4-bit samples keep their values, 0..2^depth - 1, as label ids must).
  samples,
  // Any file as a picture, CV_8UC3 BGR: grey is repeated in the three channels, 1-, 2- and
  // 4-bit grey scaled to 0..255, 16-bit samples cut to their high byte, a palette looked up,
  // alpha ignored (as OpenCV's IMREAD_COLOR reads PNG).
  bgr8,
};

// "16-bit greyscale", "8-bit RGB with alpha" ...: the bit depth and colour type in the header
// of the PNG file bytes[0, size); empty when it has no PNG header. 16-bit greyscale is
// isGrey16.
std::string describePng(const uint8_t* bytes, std::size_t size);
bool isGrey16(const uint8_t* bytes, std::size_t size);

// decodePng's fast path (png_inflate.cpp): files that are not interlaced and hold 8- or 16-bit
// grey, or (bgr8) 8-bit RGB or RGBA, decoded without libpng into `image`. False, with `image`
// untouched, for any other file and for any damage (decodePng then leaves it to libpng, which
// names the problem).
bool decodePngDirect(const uint8_t* bytes, std::size_t size, PngPixels pixels, cv::Mat& image);
// decodePng through libpng alone (the reference the fast path is tested against).
cv::Mat decodePngLibpng(const uint8_t* bytes, std::size_t size, PngPixels pixels);

// Decodes the PNG file bytes[0, size). Throws std::runtime_error saying what is wrong: not a
// PNG file, damaged or cut short, or (samples) a colour or palette file.
cv::Mat decodePng(const uint8_t* bytes, std::size_t size, PngPixels pixels);

}  // namespace unilips::io::detail
