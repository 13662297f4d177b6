#include "unilips/fseg/rerank.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace unilips::fseg {

std::vector<float> cosineScores(const std::vector<float>& image, const cv::Mat& text) {
  if (text.type() != CV_32FC1 || (text.rows > 0 && text.cols != static_cast<int>(image.size())))
    throw std::invalid_argument("cosineScores: text must be CV_32FC1 with one column per entry");
  double ni = 0;
  for (float x : image) ni += double(x) * x;
  std::vector<float> out(text.rows, 0.f);
  for (int k = 0; k < text.rows; ++k) {
    const float* t = text.ptr<float>(k);
    double dot = 0, nt = 0;
    for (int d = 0; d < text.cols; ++d) dot += double(t[d]) * image[d], nt += double(t[d]) * t[d];
    if (ni > 0 && nt > 0) out[k] = static_cast<float>(dot / std::sqrt(ni * nt));
  }
  return out;
}

std::vector<int> topK(const std::vector<float>& scores, int k) {
  std::vector<int> idx(scores.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  idx.resize(std::clamp<std::size_t>(static_cast<std::size_t>(std::max(k, 0)), 0, idx.size()));
  return idx;
}

}  // namespace unilips::fseg
