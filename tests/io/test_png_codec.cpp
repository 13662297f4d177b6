// detail::encodePng and detail::decodePng against independent codecs: OpenCV's reader and writer
// and files written here through libpng's own writer (palettes, 1- to 4-bit samples,
// interlacing, which OpenCV does not write), and the PNG specification's layout, with CRC-32s
// recomputed bit by bit here.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

#include "unilips/io/png_codec.hpp"

namespace unilips::io {
namespace {

using detail::decodePng;
using detail::decodePngDirect;
using detail::PngPixels;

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

cv::Mat cvDecode(const std::vector<uint8_t>& png, int flags) {
  const cv::Mat buffer(1, static_cast<int>(png.size()), CV_8UC1, const_cast<uint8_t*>(png.data()));
  return cv::imdecode(buffer, flags);
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() &&
         cv::countNonZero(a.reshape(1) != b.reshape(1)) == 0;
}

cv::Mat randomImage(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::theRNG().state = seed;
  cv::randu(m, 0, (CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256));
  return m;
}

// A PNG written by libpng: rows of packed samples as the format stores them (big-endian,
// high bits first), optionally a palette with transparency and Adam7 interlacing.
std::vector<uint8_t> libpngFile(int width, int height, int depth, int colour,
                                const std::vector<std::vector<uint8_t>>& rows, bool interlaced,
                                const std::vector<png_color>& palette = {},
                                const std::vector<uint8_t>& alphas = {}, int filters = -1) {
  char* data = nullptr;
  std::size_t size = 0;
  FILE* f = open_memstream(&data, &size);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, depth, colour,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty()) png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  if (!alphas.empty())
    png_set_tRNS(png, info, alphas.data(), static_cast<int>(alphas.size()), nullptr);
  if (filters >= 0) png_set_filter(png, PNG_FILTER_TYPE_BASE, filters);
  png_write_info(png, info);
  std::vector<png_bytep> pointers;
  for (const auto& r : rows) pointers.push_back(const_cast<png_bytep>(r.data()));
  png_write_image(png, pointers.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  std::vector<uint8_t> out(data, data + size);
  std::free(data);
  return out;
}

// Rows of `depth`-bit samples packed high bits first, sample (y, x) = value(y, x).
template <typename F>
std::vector<std::vector<uint8_t>> packedRows(int width, int height, int depth, F value) {
  std::vector<std::vector<uint8_t>> rows(height, std::vector<uint8_t>((width * depth + 7) / 8));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int bit = x * depth;
      rows[y][bit / 8] |= static_cast<uint8_t>(value(y, x) << (8 - depth - bit % 8));
    }
  return rows;
}

TEST(PngEncode, DecodesToTheSameSamplesWithAValidLayout) {
  // An odd width, the extreme samples and both bytes of each, and a view into a larger image
  // (rows not contiguous).
  cv::Mat big = randomImage(41, 80, CV_16UC1, 7);
  cv::Mat image = big(cv::Rect(3, 2, 37, 33));
  image.at<uint16_t>(0, 0) = 0;
  image.at<uint16_t>(0, 1) = 65535;
  image.at<uint16_t>(0, 2) = 255;
  image.at<uint16_t>(0, 3) = 256;
  image.row(5).setTo(0);  // a run for the compressor
  const std::vector<uint8_t> png = detail::encodePng(image);
  EXPECT_TRUE(same(cvDecode(png, cv::IMREAD_UNCHANGED), image));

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
  EXPECT_EQ(detail::describePng(png.data(), png.size()), "16-bit greyscale");
  EXPECT_TRUE(detail::isGrey16(png.data(), png.size()));
}

TEST(PngEncode, GreyAndColourImagesAsOpenCvReadsThem) {
  const cv::Mat grey = randomImage(19, 23, CV_8UC1, 3);
  const cv::Mat bgr = randomImage(17, 29, CV_8UC3, 4);
  const std::vector<uint8_t> g = detail::encodePng(grey), c = detail::encodePng(bgr);
  EXPECT_TRUE(same(cvDecode(g, cv::IMREAD_UNCHANGED), grey));
  EXPECT_TRUE(same(cvDecode(c, cv::IMREAD_UNCHANGED), bgr));  // channels in BGR order again
  EXPECT_EQ(detail::describePng(g.data(), g.size()), "8-bit greyscale");
  EXPECT_EQ(detail::describePng(c.data(), c.size()), "8-bit RGB");
  EXPECT_FALSE(detail::isGrey16(c.data(), c.size()));
}

TEST(PngEncode, RejectsOtherImages) {
  EXPECT_THROW(detail::encodePng(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(detail::encodePng(cv::Mat(4, 4, CV_32FC1, cv::Scalar(1))), std::invalid_argument);
  EXPECT_THROW(detail::encodePng(cv::Mat(4, 4, CV_16UC3, cv::Scalar(1, 2, 3))),
               std::invalid_argument);
}

// Files OpenCV writes (every type its PNG writer takes), read as OpenCV reads them.
TEST(PngDecode, OpenCvFilesAsOpenCvReadsThem) {
  for (const int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3, CV_8UC4, CV_16UC4}) {
    const cv::Mat image = randomImage(21, 34, type, 11 + type);
    std::vector<uint8_t> png;
    ASSERT_TRUE(cv::imencode(".png", image, png));
    const cv::Mat colour = decodePng(png.data(), png.size(), PngPixels::bgr8);
    EXPECT_TRUE(same(colour, cvDecode(png, cv::IMREAD_COLOR))) << "type " << type;
    if (CV_MAT_CN(type) == 1) {
      EXPECT_TRUE(same(decodePng(png.data(), png.size(), PngPixels::samples), image));
    } else {
      EXPECT_THROW(decodePng(png.data(), png.size(), PngPixels::samples), std::runtime_error);
    }
  }
}

TEST(PngDecode, LowBitDepthsKeepTheirValuesAsSamples) {
  for (const int depth : {1, 2, 4}) {
    for (const bool interlaced : {false, true}) {
      const int w = 13, h = 9, top = (1 << depth) - 1;
      const auto value = [&](int y, int x) { return (3 * x + 5 * y) % (top + 1); };
      const std::vector<uint8_t> png =
          libpngFile(w, h, depth, PNG_COLOR_TYPE_GRAY, packedRows(w, h, depth, value), interlaced);
      const cv::Mat samples = decodePng(png.data(), png.size(), PngPixels::samples);
      ASSERT_EQ(samples.type(), CV_8UC1);
      ASSERT_EQ(samples.size(), cv::Size(w, h));
      int wrong = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) wrong += samples.at<uint8_t>(y, x) != value(y, x);
      EXPECT_EQ(wrong, 0) << depth << "-bit, interlaced " << interlaced;
      // As a picture, the grey is scaled to 0..255 in all three channels.
      const cv::Mat colour = decodePng(png.data(), png.size(), PngPixels::bgr8);
      EXPECT_TRUE(same(colour, cvDecode(png, cv::IMREAD_COLOR)));
      EXPECT_EQ(colour.at<cv::Vec3b>(0, 1)[0], value(0, 1) * 255 / top);
    }
  }
}

TEST(PngDecode, PaletteWithTransparencyAndInterlacedColour) {
  const std::vector<png_color> palette = {{10, 20, 30}, {200, 100, 0}, {0, 255, 7}, {1, 2, 3}};
  const int w = 11, h = 7;
  const auto index = [](int y, int x) { return (x + 2 * y) % 4; };
  const std::vector<uint8_t> pal = libpngFile(w, h, 4, PNG_COLOR_TYPE_PALETTE,
                                              packedRows(w, h, 4, index), false, palette, {0, 128});
  const cv::Mat colour = decodePng(pal.data(), pal.size(), PngPixels::bgr8);
  EXPECT_TRUE(same(colour, cvDecode(pal, cv::IMREAD_COLOR)));
  const png_color& p = palette[index(3, 5)];
  EXPECT_EQ(colour.at<cv::Vec3b>(3, 5), cv::Vec3b(p.blue, p.green, p.red));
  EXPECT_THROW(decodePng(pal.data(), pal.size(), PngPixels::samples), std::runtime_error);

  std::vector<std::vector<uint8_t>> rgb(h, std::vector<uint8_t>(3 * w));
  for (int y = 0; y < h; ++y)
    for (int k = 0; k < 3 * w; ++k) rgb[y][k] = static_cast<uint8_t>(17 * y + 5 * k);
  const std::vector<uint8_t> adam7 = libpngFile(w, h, 8, PNG_COLOR_TYPE_RGB, rgb, true);
  const cv::Mat c = decodePng(adam7.data(), adam7.size(), PngPixels::bgr8);
  EXPECT_TRUE(same(c, cvDecode(adam7, cv::IMREAD_COLOR)));
  EXPECT_EQ(c.at<cv::Vec3b>(4, 2), cv::Vec3b(rgb[4][8], rgb[4][7], rgb[4][6]));
}

// The fast path (libdeflate) against libpng on the files it takes: every row filter, forced
// one at a time and mixed, grey 8/16-bit, RGB and RGBA, widths down to one pixel.
TEST(PngDecode, DirectDecodingEqualsLibpng) {
  struct Kind {
    int colour, depth, channels;
  };
  const Kind kinds[] = {{PNG_COLOR_TYPE_GRAY, 8, 1},
                        {PNG_COLOR_TYPE_GRAY, 16, 1},
                        {PNG_COLOR_TYPE_RGB, 8, 3},
                        {PNG_COLOR_TYPE_RGB_ALPHA, 8, 4}};
  const int filters[] = {PNG_FILTER_NONE, PNG_FILTER_SUB,   PNG_FILTER_UP,
                         PNG_FILTER_AVG,  PNG_FILTER_PAETH, PNG_ALL_FILTERS};
  std::mt19937 rng(3);
  int files = 0;
  for (const Kind& k : kinds)
    for (const int f : filters)
      for (const cv::Size size : {cv::Size(1, 1), cv::Size(1, 5), cv::Size(29, 13)}) {
        // Smooth rows with noise (every filter has something to predict), then a few levels
        // (ties between Paeth's predictors, which it must break as the specification says).
        const int row_bytes = size.width * k.channels * k.depth / 8;
        std::vector<std::vector<uint8_t>> rows(size.height, std::vector<uint8_t>(row_bytes));
        for (int y = 0; y < size.height; ++y)
          for (int i = 0; i < row_bytes; ++i)
            rows[y][i] = static_cast<uint8_t>(y < size.height / 2
                                                  ? 3 * i + 7 * y + static_cast<int>(rng() % 9)
                                                  : 100 + static_cast<int>(rng() % 4));
        const std::vector<uint8_t> png =
            libpngFile(size.width, size.height, k.depth, k.colour, rows, false, {}, {}, f);
        for (const PngPixels pixels : {PngPixels::samples, PngPixels::bgr8}) {
          if (pixels == PngPixels::samples && k.channels != 1) continue;
          cv::Mat direct;
          ASSERT_TRUE(decodePngDirect(png.data(), png.size(), pixels, direct))
              << "colour " << k.colour << " filter " << f;
          EXPECT_TRUE(same(direct, detail::decodePngLibpng(png.data(), png.size(), pixels)))
              << "colour " << k.colour << ", " << k.depth << "-bit, filter " << f << ", "
              << size.width << " x " << size.height;
          ++files;
        }
      }
  EXPECT_EQ(files, 6 * 3 * (2 + 2 + 1 + 1));
  // OpenCV's files and ours (their own filter choices) too.
  for (const int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_8UC4}) {
    const cv::Mat image = randomImage(23, 31, type, 40 + type);
    std::vector<uint8_t> png;
    ASSERT_TRUE(cv::imencode(".png", image, png));
    cv::Mat direct;
    ASSERT_TRUE(decodePngDirect(png.data(), png.size(), PngPixels::bgr8, direct));
    EXPECT_TRUE(same(direct, detail::decodePngLibpng(png.data(), png.size(), PngPixels::bgr8)));
  }
}

TEST(PngDecode, DirectDecodingLeavesTheRestToLibpng) {
  cv::Mat image;
  const std::vector<uint8_t> grey = detail::encodePng(randomImage(9, 11, CV_16UC1, 8));
  std::vector<uint8_t> bad_idat = grey;
  bad_idat[8 + 25 + 8] ^= 0x40;  // the first byte of the IDAT data: its CRC no longer holds
  EXPECT_FALSE(decodePngDirect(bad_idat.data(), bad_idat.size(), PngPixels::samples, image));
  EXPECT_THROW(decodePng(bad_idat.data(), bad_idat.size(), PngPixels::samples), std::runtime_error);
  const std::vector<uint8_t> cut(grey.begin(), grey.end() - 12);  // no IEND
  EXPECT_FALSE(decodePngDirect(cut.data(), cut.size(), PngPixels::samples, image));
  std::vector<uint8_t> rgb16;
  ASSERT_TRUE(cv::imencode(".png", randomImage(4, 5, CV_16UC3, 9), rgb16));
  EXPECT_FALSE(decodePngDirect(rgb16.data(), rgb16.size(), PngPixels::bgr8, image));
  const int w = 6, h = 4;
  const auto value = [](int y, int x) { return (x + y) % 4; };
  const std::vector<uint8_t> two_bit =
      libpngFile(w, h, 2, PNG_COLOR_TYPE_GRAY, packedRows(w, h, 2, value), false);
  const std::vector<uint8_t> adam7 =
      libpngFile(w, h, 8, PNG_COLOR_TYPE_GRAY,
                 std::vector<std::vector<uint8_t>>(h, std::vector<uint8_t>(w, 5)), true);
  EXPECT_FALSE(decodePngDirect(two_bit.data(), two_bit.size(), PngPixels::samples, image));
  EXPECT_FALSE(decodePngDirect(adam7.data(), adam7.size(), PngPixels::samples, image));
  // Image data that resumes after another chunk (libpng refuses it), and a chunk name that is
  // not four letters.
  std::vector<uint8_t> split(grey.begin(), grey.begin() + 8 + 25);  // signature, IHDR
  const uint32_t idat_n = bigEndian32(&grey[33]);
  const auto chunk = [&](const char* type, const uint8_t* data, uint32_t n) {
    const uint8_t length[4] = {static_cast<uint8_t>(n >> 24), static_cast<uint8_t>(n >> 16),
                               static_cast<uint8_t>(n >> 8), static_cast<uint8_t>(n)};
    split.insert(split.end(), length, length + 4);
    const std::size_t from = split.size();
    split.insert(split.end(), type, type + 4);
    split.insert(split.end(), data, data + n);
    const uint32_t crc = crc32Reference(&split[from], 4 + n);
    const uint8_t c[4] = {static_cast<uint8_t>(crc >> 24), static_cast<uint8_t>(crc >> 16),
                          static_cast<uint8_t>(crc >> 8), static_cast<uint8_t>(crc)};
    split.insert(split.end(), c, c + 4);
  };
  const uint8_t* stream = &grey[33 + 8];
  const uint8_t text[] = {'k', 0, 'v'};
  chunk("IDAT", stream, idat_n / 2);
  chunk("tEXt", text, 3);
  chunk("IDAT", stream + idat_n / 2, idat_n - idat_n / 2);
  chunk("IEND", nullptr, 0);
  EXPECT_FALSE(decodePngDirect(split.data(), split.size(), PngPixels::samples, image));
  split.resize(8 + 25);
  chunk("IDAT", stream, idat_n);
  chunk("t#Xt", text, 3);
  chunk("IEND", nullptr, 0);
  EXPECT_FALSE(decodePngDirect(split.data(), split.size(), PngPixels::samples, image));
  EXPECT_TRUE(image.empty());  // untouched by every refusal
  // A header that promises far more pixels than the file holds: refused before any allocation,
  // with the library's error type.
  std::vector<uint8_t> huge = grey;
  huge[16 + 1] = 0x01, huge[20 + 1] = 0x01;  // 65,536 + 11 wide, 65,536 + 9 high
  const uint32_t crc = crc32Reference(&huge[12], 17);
  huge[29] = static_cast<uint8_t>(crc >> 24), huge[30] = static_cast<uint8_t>(crc >> 16);
  huge[31] = static_cast<uint8_t>(crc >> 8), huge[32] = static_cast<uint8_t>(crc);
  EXPECT_FALSE(decodePngDirect(huge.data(), huge.size(), PngPixels::samples, image));
  try {
    decodePng(huge.data(), huge.size(), PngPixels::samples);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("promises more pixels"), std::string::npos) << e.what();
  }
  EXPECT_EQ(decodePng(adam7.data(), adam7.size(), PngPixels::samples).at<uint8_t>(3, 5), 5);
}

TEST(PngDecode, BrokenFilesThrowSayingWhy) {
  const std::vector<uint8_t> png = detail::encodePng(randomImage(30, 40, CV_16UC1, 5));
  const auto message = [](const std::vector<uint8_t>& bytes, PngPixels pixels) {
    try {
      decodePng(bytes.data(), bytes.size(), pixels);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::vector<uint8_t> junk = {'n', 'o', 't', ' ', 'a', ' ', 'p', 'n', 'g'};
  EXPECT_NE(message(junk, PngPixels::bgr8).find("not a PNG file"), std::string::npos);
  EXPECT_NE(message({}, PngPixels::samples).find("not a PNG file"), std::string::npos);
  const std::vector<uint8_t> cut(png.begin(), png.begin() + static_cast<long>(png.size() / 2));
  EXPECT_NE(message(cut, PngPixels::samples).find("cannot decode"), std::string::npos);
  std::vector<uint8_t> bad_crc = png;
  bad_crc[8 + 8 + 13] ^= 1;  // the IHDR chunk's CRC
  EXPECT_NE(message(bad_crc, PngPixels::samples).find("cannot decode"), std::string::npos);
  std::vector<uint8_t> rgb;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(3, 3, CV_8UC3, cv::Scalar(1, 2, 3)), rgb));
  EXPECT_NE(message(rgb, PngPixels::samples).find("RGB PNG"), std::string::npos);
  EXPECT_EQ(detail::describePng(junk.data(), junk.size()), "");
}

}  // namespace
}  // namespace unilips::io
