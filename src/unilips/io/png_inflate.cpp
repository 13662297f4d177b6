// decodePngDirect: the PNG files the pipeline reads by the thousand (depth and label maps, camera
// images: not interlaced, 8- or 16-bit grey, 8-bit RGB or RGBA) decoded without libpng: the
// chunks' CRC-32s checked, the concatenated IDAT data inflated by libdeflate (about three times
// faster than zlib, which libpng uses), the rows unfiltered (ISO/IEC 15948, section 9: None,
// Sub, Up, Average, Paeth). Anything else, or anything wrong, is left to libpng.
#include <libdeflate.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "unilips/io/png_codec.hpp"

namespace unilips::io::detail {
namespace {

uint32_t bigEndian32(const uint8_t* p) {
  return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | p[3];
}

struct FreeDecompressor {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

libdeflate_decompressor* decompressor() {
  thread_local std::unique_ptr<libdeflate_decompressor, FreeDecompressor> d(
      libdeflate_alloc_decompressor());
  return d.get();
}

bool isLetter(uint8_t c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}

// The buffers stay for the thread's next file unless they hold a very large image, whatever
// way decodePngDirect returns.
struct TrimOnExit {
  std::vector<uint8_t>& a;
  std::vector<uint8_t>& b;
  ~TrimOnExit() {
    constexpr std::size_t kKeep = std::size_t{32} << 20;
    if (a.capacity() > kKeep) std::vector<uint8_t>().swap(a);
    if (b.capacity() > kKeep) std::vector<uint8_t>().swap(b);
  }
};

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

// Undoes the filter of one row in place (row[-1] is its filter byte; prior: the row above,
// unfiltered, or null for the first). bpp: bytes per complete pixel. False on an unknown filter.
bool unfilter(uint8_t* row, const uint8_t* prior, std::size_t n, std::size_t bpp) {
  const uint8_t filter = row[-1];
  switch (filter) {
    case 0:
      return true;
    case 1:
      for (std::size_t i = bpp; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + row[i - bpp]);
      return true;
    case 2:
      if (prior)
        for (std::size_t i = 0; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + prior[i]);
      return true;
    case 3:
      for (std::size_t i = 0; i < n; ++i) {
        const int left = i >= bpp ? row[i - bpp] : 0, up = prior ? prior[i] : 0;
        row[i] = static_cast<uint8_t>(row[i] + ((left + up) >> 1));
      }
      return true;
    case 4:
      for (std::size_t i = 0; i < n; ++i) {
        const int left = i >= bpp ? row[i - bpp] : 0, up = prior ? prior[i] : 0;
        const int corner = i >= bpp && prior ? prior[i - bpp] : 0;
        row[i] = static_cast<uint8_t>(row[i] + paeth(left, up, corner));
      }
      return true;
    default:
      return false;
  }
}

}  // namespace

bool decodePngDirect(const uint8_t* bytes, std::size_t size, PngPixels pixels, cv::Mat& image) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 + 25 || std::memcmp(bytes, kSignature, 8) != 0) return false;
  // The chunks: IHDR first, every CRC right, the IDATs consecutive, IEND last; unknown critical
  // chunks (and PLTE: palette files), names that are not four letters and ancillary chunks over
  // libpng's 8 MB limit go to libpng, as do images wider or taller than its 10^6 pixels.
  std::size_t at = 8;
  uint32_t width = 0, height = 0;
  int depth = 0, colour = -1;
  thread_local std::vector<uint8_t> idat, raw;  // reused by the thread's next file
  const TrimOnExit trim{idat, raw};
  idat.clear();
  bool ended = false, in_idat = false, idat_done = false;
  while (!ended) {
    if (size - at < 12) return false;
    const uint32_t n = bigEndian32(bytes + at);
    if (n > size - at - 12) return false;
    const uint8_t* type = bytes + at + 4;
    const uint8_t* data = type + 4;
    if (!isLetter(type[0]) || !isLetter(type[1]) || !isLetter(type[2]) || !isLetter(type[3]))
      return false;
    const bool is_idat = std::memcmp(type, "IDAT", 4) == 0;
    if (is_idat && idat_done) return false;  // image data resumed after another chunk
    if (in_idat && !is_idat) idat_done = true;
    in_idat = is_idat;
    if (!is_idat && n > 8000000) return false;
    if (libdeflate_crc32(0, type, 4 + n) != bigEndian32(data + n)) return false;
    if (std::memcmp(type, "IHDR", 4) == 0) {
      if (at != 8 || n != 13) return false;
      width = bigEndian32(data), height = bigEndian32(data + 4);
      depth = data[8], colour = data[9];
      if (data[10] != 0 || data[11] != 0 || data[12] != 0) return false;  // interlaced ...
    } else if (is_idat) {
      idat.insert(idat.end(), data, data + n);
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      ended = true;
    } else if (!(type[0] & 0x20)) {
      return false;  // a critical chunk other than IHDR, IDAT and IEND
    }
    at += 12 + n;
  }
  std::size_t channels = 0;
  if (colour == 0 && (depth == 8 || depth == 16))
    channels = 1;
  else if (pixels == PngPixels::bgr8 && colour == 2 && depth == 8)
    channels = 3;
  else if (pixels == PngPixels::bgr8 && colour == 6 && depth == 8)
    channels = 4;
  else
    return false;
  if (width == 0 || height == 0 || width > 1000000 || height > 1000000) return false;
  const std::size_t bpp = channels * static_cast<std::size_t>(depth / 8);
  const std::size_t row_bytes = bpp * width, stride = row_bytes + 1;
  // DEFLATE expands at most about 1032 to 1: a header promising more is left to libpng.
  if (stride * height > 1100 * idat.size() + 1024) return false;
  libdeflate_decompressor* inflater = decompressor();
  if (!inflater) return false;  // out of memory: libpng's turn
  try {
    raw.resize(stride * height);
  } catch (const std::bad_alloc&) {
    return false;  // libpng's turn, which reports it
  }
  if (libdeflate_zlib_decompress(inflater, idat.data(), idat.size(), raw.data(), raw.size(),
                                 nullptr) != LIBDEFLATE_SUCCESS)
    return false;
  for (std::size_t y = 0; y < height; ++y)
    if (!unfilter(&raw[y * stride + 1], y ? &raw[(y - 1) * stride + 1] : nullptr, row_bytes, bpp))
      return false;

  const int rows = static_cast<int>(height), cols = static_cast<int>(width);
  const bool wide = depth == 16;
  if (pixels == PngPixels::samples)
    image.create(rows, cols, wide ? CV_16UC1 : CV_8UC1);
  else
    image.create(rows, cols, CV_8UC3);
  for (int y = 0; y < rows; ++y) {
    const uint8_t* src = &raw[static_cast<std::size_t>(y) * stride + 1];
    if (pixels == PngPixels::samples) {
      if (!wide) {
        std::memcpy(image.ptr<uint8_t>(y), src, row_bytes);
      } else {
        uint16_t* dst = image.ptr<uint16_t>(y);
        for (int x = 0; x < cols; ++x)
          dst[x] = static_cast<uint16_t>(src[2 * x] << 8 | src[2 * x + 1]);
      }
      continue;
    }
    uint8_t* dst = image.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      const uint8_t* px = src + static_cast<std::size_t>(x) * bpp;
      if (channels == 1) {  // grey (the high byte of a 16-bit sample) in all three channels
        dst[3 * x] = dst[3 * x + 1] = dst[3 * x + 2] = px[0];
      } else {  // RGB(A) -> BGR, alpha dropped
        dst[3 * x] = px[2], dst[3 * x + 1] = px[1], dst[3 * x + 2] = px[0];
      }
    }
  }
  return true;
}

}  // namespace unilips::io::detail
