#pragma once
// TorchScript fixture modules for the fseg tests, compiled from source in C++ and saved to files
// (no downloaded weights). Every fixture "segments by colour": a pixel belongs to the palette
// entry whose colour is nearest in a shading-tolerant feature space (2 x chromaticity, plus
// brightness), and each entry carries an integer value (class id, vocabulary row, word index,
// mask cluster) that the role outputs. Only fixtures.cpp includes LibTorch.
#include <array>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace unilips::fseg::fixtures {

struct Palette {
  std::vector<std::array<float, 3>> rgb;  // entry colours, RGB 0..255
  std::vector<int64_t> value;             // what each entry stands for
  void add(std::array<float, 3> c, int64_t v) { rgb.push_back(c), value.push_back(v); }
};

// Closed-set segmenter: per pixel the value of the nearest entry, as integer ids [1, H, W] or,
// with `logits`, one-hot float scores [1, num_classes, H, W].
void saveSegmenter(const std::filesystem::path& path, const Palette& p, bool logits = false,
                   int num_classes = 0);
// Mask generator: pixels whose nearest entry is closer than `max_dist` (feature units) form one
// mask per (entry value, tile) of a tiles_x x tiles_y grid; values are 0..clusters-1.
void saveMaskGenerator(const std::filesystem::path& path, const Palette& p, float max_dist,
                       int clusters, int tiles_x, int tiles_y);
// Captioner: returns words[value] of the entries that cover at least `min_share` of the crop,
// most pixels first, as List[str].
void saveCaptioner(const std::filesystem::path& path, const Palette& p,
                   const std::vector<std::string>& words, float min_share);
// Image-text scorer: the crop's histogram of entry values (vocabulary rows) over `dims` bins,
// as [1, dims]; pair with identity text embeddings.
void saveImageTextScorer(const std::filesystem::path& path, const Palette& p, int dims);
// Per-pixel scorer: score of vocabulary row v at a pixel = -(distance to the nearest entry of
// value v); output text [K, dims] @ scores [dims, H, W]. Pair with identity text embeddings.
void savePixelScorer(const std::filesystem::path& path, const Palette& p, int dims);

// Any module: `source` is TorchScript method definitions (forward and helpers).
void saveModule(const std::filesystem::path& path, const std::string& source);
// A CV_32FC1 matrix as a float tensor file (torch::pickle_save, what torch.save writes).
void saveTensor(const std::filesystem::path& path, const cv::Mat& m);
// A fresh, empty temporary folder for one test.
std::filesystem::path tempDir(const std::string& name);

}  // namespace unilips::fseg::fixtures
