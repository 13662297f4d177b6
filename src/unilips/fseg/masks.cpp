#include "unilips/fseg/masks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace unilips::fseg {

MaskRegions resolveMasks(const std::vector<cv::Mat>& masks, cv::Size size, int min_pixels) {
  if (!masks.empty()) size = masks.front().size();
  for (const auto& m : masks)
    if (m.type() != CV_8UC1 || m.size() != size)
      throw std::invalid_argument("resolveMasks: masks must be CV_8UC1 of one size");
  std::vector<int> area(masks.size());
  for (std::size_t i = 0; i < masks.size(); ++i) area[i] = cv::countNonZero(masks[i]);
  // Paint the largest first so that smaller masks overwrite it; stable for equal areas, painted
  // in reverse so the earlier mask ends on top.
  std::vector<int> order(masks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return area[a] != area[b] ? area[a] > area[b] : a > b; });
  MaskRegions r;
  r.owner = cv::Mat(size, CV_32SC1, cv::Scalar(-1));
  for (int i : order) r.owner.setTo(cv::Scalar(i), masks[i]);
  r.pixels.assign(masks.size(), 0);
  std::vector<int> x0(masks.size(), size.width), y0(masks.size(), size.height),
      x1(masks.size(), -1), y1(masks.size(), -1);
  for (int v = 0; v < size.height; ++v) {
    const int* o = r.owner.ptr<int>(v);
    for (int u = 0; u < size.width; ++u) {
      if (o[u] < 0) continue;
      const int i = o[u];
      ++r.pixels[i];
      x0[i] = std::min(x0[i], u), x1[i] = std::max(x1[i], u);
      y0[i] = std::min(y0[i], v), y1[i] = std::max(y1[i], v);
    }
  }
  r.boxes.assign(masks.size(), cv::Rect());
  std::vector<bool> dropped(masks.size(), false);
  bool any_dropped = false;
  for (std::size_t i = 0; i < masks.size(); ++i) {
    if (r.pixels[i] > 0 && r.pixels[i] >= min_pixels) {
      r.boxes[i] = cv::Rect(x0[i], y0[i], x1[i] - x0[i] + 1, y1[i] - y0[i] + 1);
    } else {
      dropped[i] = r.pixels[i] > 0;
      any_dropped = any_dropped || dropped[i];
      r.pixels[i] = 0;
    }
  }
  if (any_dropped)
    r.owner.forEach<int>([&](int& o, const int*) {
      if (o >= 0 && dropped[o]) o = -1;
    });
  return r;
}

cv::Rect scaledBox(const cv::Rect& box, double scale, int min_side, cv::Size image) {
  const double cx = box.x + 0.5 * box.width, cy = box.y + 0.5 * box.height;
  const double w = std::max(box.width * scale, static_cast<double>(min_side));
  const double h = std::max(box.height * scale, static_cast<double>(min_side));
  const int x0 = static_cast<int>(std::lround(cx - 0.5 * w));
  const int y0 = static_cast<int>(std::lround(cy - 0.5 * h));
  const int x1 = static_cast<int>(std::lround(cx + 0.5 * w));
  const int y1 = static_cast<int>(std::lround(cy + 0.5 * h));
  return cv::Rect(cv::Point(x0, y0), cv::Point(x1, y1)) & cv::Rect(cv::Point(0, 0), image);
}

}  // namespace unilips::fseg
