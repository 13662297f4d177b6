#pragma once
// The two per-pixel votes of the ensemble (paper §3.2).
#include <opencv2/core.hpp>
#include <vector>

namespace unilips::fseg {

struct MaskVote {
  int winner = -1;          // shortlist index that wins, -1 when the mask has no pixel here
  std::vector<int> counts;  // pixels voting for each shortlist index
};

// Majority vote inside one mask: each pixel where `owner` == `mask` votes for its best shortlist
// entry `best` (CV_32SC1 indices 0..num_classes-1; others are ignored); the entry with the most
// pixels wins and labels the whole mask. Equal pixel counts: the lower index, i.e. the entry the
// image-text scorer ranked higher. `best` and `owner` are views of one size (e.g. a crop).
// Throws std::invalid_argument on a type or size mismatch.
MaskVote voteInMask(const cv::Mat& best, const cv::Mat& owner, int mask, int num_classes);

// Pixels outside every mask: per pixel, the SemanticKITTI id (CV_16UC1 maps of one size, one
// per closed-set segmenter, in segmenter order) most segmenters agree on; equal counts go to the
// earliest segmenter's id among the tied. Throws std::invalid_argument on no maps or a mismatch.
cv::Mat closedSetVote(const std::vector<cv::Mat>& labels);

}  // namespace unilips::fseg
