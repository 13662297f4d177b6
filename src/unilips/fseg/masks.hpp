#pragma once
// Mask bookkeeping of the ensemble: which mask owns each pixel, and each mask's box.
#include <opencv2/core.hpp>
#include <vector>

namespace unilips::fseg {

struct MaskRegions {
  cv::Mat owner;                // CV_32SC1, index into `masks` of the owning mask, -1 = none
  std::vector<int> pixels;      // pixels owned by each input mask (0 for dropped masks)
  std::vector<cv::Rect> boxes;  // bounding box of the owned pixels (empty for dropped masks)
};

// masks: CV_8UC1 images of one size, non-zero = inside. A pixel covered by several masks belongs
// to the one with the smallest area (finer masks win; equal areas: the earlier mask). Masks that
// own fewer than `min_pixels` pixels are dropped and their pixels get owner -1. Throws
// std::invalid_argument on a size or type mismatch. `size` is used when `masks` is empty.
MaskRegions resolveMasks(const std::vector<cv::Mat>& masks, cv::Size size, int min_pixels);

// Box `box` scaled by `scale` about its centre, grown to at least `min_side` pixels per side,
// clipped to an image of `image` size. Scale 1 returns the box itself (clipped).
cv::Rect scaledBox(const cv::Rect& box, double scale, int min_side, cv::Size image);

}  // namespace unilips::fseg
