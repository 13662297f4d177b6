#pragma once
// Re-ranking of a mask's candidates by the image-text scorer (paper §3.2: CLIP on the tight
// crop) and the top-k shortlist.
#include <opencv2/core.hpp>
#include <vector>

namespace unilips::fseg {

// Cosine similarity of `image` (length D) with each row of `text` (CV_32FC1, K x D). A zero
// vector scores 0. Throws std::invalid_argument when D differs.
std::vector<float> cosineScores(const std::vector<float>& image, const cv::Mat& text);

// Indices of the k highest scores, best first; equal scores keep their input order (so the
// proposal order - closed-set segmenters first - breaks ties). k is clipped to the list size.
std::vector<int> topK(const std::vector<float>& scores, int k);

}  // namespace unilips::fseg
