// decodePng through libpng's sequential reader. libpng reports errors by longjmp back to the
// setjmp in readImage: the frames it unwinds (libpng's and our read callbacks) hold no C++
// object, and the objects of readImage's own frame (the libpng structures' guard) were made
// before the setjmp; the image and the message live in the caller's frame.
#include <png.h>

#include <bit>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "unilips/io/png_codec.hpp"

namespace unilips::io::detail {
namespace {

struct Reader {
  const uint8_t* bytes;
  std::size_t size, at;
  char message[256];  // libpng's error message, or ours
};

void readBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (n > r->size - r->at) png_error(png, "the file ends before the image does");
  std::memcpy(out, r->bytes + r->at, n);
  r->at += n;
}

void onError(png_structp png, png_const_charp message) {
  auto* r = static_cast<Reader*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", message);
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}  // e.g. a bad CRC of an ancillary chunk

const char* colourName(int colour_type) {
  switch (colour_type) {
    case PNG_COLOR_TYPE_GRAY:
      return "greyscale";
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      return "greyscale with alpha";
    case PNG_COLOR_TYPE_PALETTE:
      return "palette";
    case PNG_COLOR_TYPE_RGB:
      return "RGB";
    case PNG_COLOR_TYPE_RGB_ALPHA:
      return "RGB with alpha";
    default:
      return "unknown colour type";
  }
}

// libpng's read and info structures, destroyed when the reading ends, by return, longjmp or
// exception (made before the setjmp, so the jump skips no destructor).
struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  }
};

// Reads the whole image into `image`; false with r.message set on an error. Only plain data
// lives in this frame between the setjmp and the end of the reading.
bool readImage(Reader& r, PngPixels pixels, cv::Mat& image) {
  ReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, onError, onWarning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) {
    std::snprintf(r.message, sizeof r.message, "out of memory");
    return false;
  }
  png_structp png = s.png;
  png_infop info = s.info;
  png_bytep* volatile rows = nullptr;
  if (setjmp(png_jmpbuf(png))) {
    delete[] rows;
    return false;
  }
  png_set_read_fn(png, &r, readBytes);
  png_read_info(png, info);
  const int colour = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
  if (pixels == PngPixels::samples) {
    if (colour != PNG_COLOR_TYPE_GRAY) {
      std::snprintf(r.message, sizeof r.message, "a %s PNG, not a single-channel greyscale image",
                    colourName(colour));
      return false;
    }
    if (depth < 8) png_set_packing(png);  // one byte per sample, the value kept
    if (depth == 16 && std::endian::native == std::endian::little)
      png_set_swap(png);  // the host's byte order, as uint16_t
  } else {
    if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (depth == 16) png_set_strip_16(png);
    // Alpha, or the alpha a palette's transparency entries would expand to, is dropped.
    if ((colour & PNG_COLOR_MASK_ALPHA) || png_get_valid(png, info, PNG_INFO_tRNS))
      png_set_strip_alpha(png);
    if (colour == PNG_COLOR_TYPE_GRAY || colour == PNG_COLOR_TYPE_GRAY_ALPHA)
      png_set_gray_to_rgb(png);
    png_set_bgr(png);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const auto width = static_cast<int>(png_get_image_width(png, info));
  const auto height = static_cast<int>(png_get_image_height(png, info));
  const int type = pixels == PngPixels::bgr8 ? CV_8UC3 : depth == 16 ? CV_16UC1 : CV_8UC1;
  // DEFLATE expands at most about 1032 to 1: a header promising more pixels than the file can
  // hold is refused before the image is allocated.
  if (static_cast<double>(png_get_rowbytes(png, info)) * height > 1100.0 * r.size + 1024)
    png_error(png, "the header promises more pixels than the file can hold");
  image.create(height, width, type);
  if (png_get_rowbytes(png, info) != static_cast<png_size_t>(image.cols) * image.elemSize())
    png_error(png, "unexpected row size after conversion");
  rows = new png_bytep[static_cast<std::size_t>(height)];
  for (int y = 0; y < height; ++y) rows[y] = image.ptr<uint8_t>(y);
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  delete[] rows;
  return true;
}

// The header's bit depth and colour type (IHDR is the first chunk, right after the signature).
bool headerOf(const uint8_t* bytes, std::size_t size, int& depth, int& colour) {
  if (size < 8 + 8 + 13 || png_sig_cmp(bytes, 0, 8) != 0 || std::memcmp(bytes + 12, "IHDR", 4))
    return false;
  depth = bytes[24], colour = bytes[25];
  return true;
}

}  // namespace

std::string describePng(const uint8_t* bytes, std::size_t size) {
  int depth = 0, colour = 0;
  if (!headerOf(bytes, size, depth, colour)) return {};
  return std::to_string(depth) + "-bit " + colourName(colour);
}

bool isGrey16(const uint8_t* bytes, std::size_t size) {
  int depth = 0, colour = 0;
  return headerOf(bytes, size, depth, colour) && depth == 16 && colour == PNG_COLOR_TYPE_GRAY;
}

cv::Mat decodePngLibpng(const uint8_t* bytes, std::size_t size, PngPixels pixels) {
  if (size < 8 || png_sig_cmp(bytes, 0, 8) != 0)
    throw std::runtime_error("not a PNG file (no PNG signature)");
  Reader r{bytes, size, 0, {}};
  cv::Mat image;
  if (!readImage(r, pixels, image)) {
    image.release();
    throw std::runtime_error(std::string("cannot decode the PNG file: ") + r.message);
  }
  return image;
}

cv::Mat decodePng(const uint8_t* bytes, std::size_t size, PngPixels pixels) {
  cv::Mat image;
  if (decodePngDirect(bytes, size, pixels, image)) return image;
  return decodePngLibpng(bytes, size, pixels);
}

}  // namespace unilips::io::detail
