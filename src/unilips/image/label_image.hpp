#pragma once
// 2D label maps: a segmenter's class-id image in its own label space, turned into SemanticKITTI
// ids through a core::LabelTable.
#include <opencv2/core.hpp>

#include "unilips/core/label_table.hpp"

namespace unilips::image {

// source: single-channel CV_8U or CV_16U class ids. Returns CV_16UC1 SemanticKITTI ids, same
// size. Throws std::invalid_argument on another type.
cv::Mat mapLabelImage(const cv::Mat& source, const core::LabelTable& table);

}  // namespace unilips::image
