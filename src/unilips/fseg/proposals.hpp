#pragma once
// The proposal list of one mask (paper §3.2): the most frequent class of each closed-set
// segmenter inside the mask, in segmenter order, then the captioner's classes; each class once.
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace unilips::fseg {

// Most frequent value of `ids` (CV_32SC1 class ids) over the pixels where `owner` (CV_32SC1,
// same size) equals `mask`, looked at inside `box` only. Equal counts: the smaller id.
// nullopt when the mask owns no pixel in the box. Throws std::invalid_argument on a type or size
// mismatch.
std::optional<int32_t> mostFrequentId(const cv::Mat& ids, const cv::Mat& owner, int mask,
                                      const cv::Rect& box);

// Appends `id` unless already present (first occurrence keeps its place).
void appendUnique(std::vector<uint16_t>& list, uint16_t id);

// closed_set (one SemanticKITTI id per segmenter, in segmenter order), then caption classes.
std::vector<uint16_t> stackProposals(const std::vector<uint16_t>& closed_set,
                                     const std::vector<uint16_t>& caption);

}  // namespace unilips::fseg
