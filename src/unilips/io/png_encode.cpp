// encodePng: the PNG container (ISO/IEC 15948, "PNG (Portable Network Graphics)
// Specification"): the signature, IHDR, one IDAT holding the zlib stream of the scanlines (each
// a filter byte, 0 = none, then big-endian samples), IEND; every chunk is length, type, data
// and the CRC-32 of type and data.
#include <libdeflate.h>

#include <array>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "unilips/io/png_codec.hpp"

namespace unilips::io::detail {
namespace {

void putBigEndian32(uint8_t* at, uint32_t v) {
  at[0] = static_cast<uint8_t>(v >> 24), at[1] = static_cast<uint8_t>(v >> 16);
  at[2] = static_cast<uint8_t>(v >> 8), at[3] = static_cast<uint8_t>(v);
}

// Appends a chunk whose data is data[0, n).
void appendChunk(std::vector<uint8_t>& out, const char (&type)[5], const uint8_t* data,
                 std::size_t n) {
  const std::size_t at = out.size();
  out.resize(at + 12 + n);
  putBigEndian32(&out[at], static_cast<uint32_t>(n));
  std::memcpy(&out[at + 4], type, 4);
  if (n) std::memcpy(&out[at + 8], data, n);
  const uint32_t crc = libdeflate_crc32(0, &out[at + 4], 4 + n);
  putBigEndian32(&out[at + 8 + n], crc);
}

struct FreeCompressor {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// Level 1, libdeflate's fastest: on dense depth maps 186 KB against OpenCV's 260 KB.
libdeflate_compressor* compressor() {
  thread_local std::unique_ptr<libdeflate_compressor, FreeCompressor> c(
      libdeflate_alloc_compressor(1));
  if (!c) throw std::runtime_error("PNG encoding: cannot allocate a compressor");
  return c.get();
}

// The scanlines of row r: the filter byte (0, none), then the samples, big-endian (16 bit) or
// in RGB order (colour).
void putRow(const cv::Mat& image, int r, uint8_t* dst) {
  *dst++ = 0;
  const auto width = static_cast<std::size_t>(image.cols);
  if (image.type() == CV_16UC1) {
    const uint16_t* src = image.ptr<uint16_t>(r);
    for (std::size_t c = 0; c < width; ++c) {
      dst[2 * c] = static_cast<uint8_t>(src[c] >> 8);
      dst[2 * c + 1] = static_cast<uint8_t>(src[c] & 0xff);
    }
  } else if (image.type() == CV_8UC3) {
    const uint8_t* src = image.ptr<uint8_t>(r);
    for (std::size_t c = 0; c < width; ++c) {
      dst[3 * c] = src[3 * c + 2];
      dst[3 * c + 1] = src[3 * c + 1];
      dst[3 * c + 2] = src[3 * c];
    }
  } else {
    std::memcpy(dst, image.ptr<uint8_t>(r), width);
  }
}

}  // namespace

std::vector<uint8_t> encodePng(const cv::Mat& image) {
  const int type = image.type();
  if (image.empty() || (type != CV_8UC1 && type != CV_16UC1 && type != CV_8UC3))
    throw std::invalid_argument(
        "encodePng: a non-empty CV_8UC1, CV_16UC1 or CV_8UC3 image expected");
  const auto width = static_cast<std::size_t>(image.cols);
  const auto height = static_cast<std::size_t>(image.rows);
  const std::size_t row_bytes = 1 + image.elemSize() * width;
  thread_local std::vector<uint8_t> scanlines, stream;  // reused by the thread's next image
  scanlines.resize(row_bytes * height);
  for (std::size_t r = 0; r < height; ++r)
    putRow(image, static_cast<int>(r), &scanlines[r * row_bytes]);
  libdeflate_compressor* c = compressor();
  stream.resize(libdeflate_zlib_compress_bound(c, scanlines.size()));
  const std::size_t stream_bytes =
      libdeflate_zlib_compress(c, scanlines.data(), scanlines.size(), stream.data(), stream.size());
  if (stream_bytes == 0) throw std::runtime_error("PNG encoding: compression failed");

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  png.reserve(8 + 25 + 12 + stream_bytes + 12);
  std::array<uint8_t, 13> header{};
  putBigEndian32(&header[0], static_cast<uint32_t>(width));
  putBigEndian32(&header[4], static_cast<uint32_t>(height));
  header[8] = type == CV_16UC1 ? 16 : 8;  // bit depth
  header[9] = type == CV_8UC3 ? 2 : 0;    // colour type: RGB or greyscale
  // compression, filter and interlace methods 0
  appendChunk(png, "IHDR", header.data(), header.size());
  appendChunk(png, "IDAT", stream.data(), stream_bytes);
  appendChunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace unilips::io::detail
