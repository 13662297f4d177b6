#include "unilips/fseg/proposals.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace unilips::fseg {

std::optional<int32_t> mostFrequentId(const cv::Mat& ids, const cv::Mat& owner, int mask,
                                      const cv::Rect& box) {
  if (ids.type() != CV_32SC1 || owner.type() != CV_32SC1 || ids.size() != owner.size())
    throw std::invalid_argument("mostFrequentId: ids and owner must be CV_32SC1 of one size");
  const cv::Rect r = box & cv::Rect(0, 0, ids.cols, ids.rows);
  std::unordered_map<int32_t, int> counts;
  for (int v = r.y; v < r.y + r.height; ++v) {
    const int32_t* id = ids.ptr<int32_t>(v);
    const int* o = owner.ptr<int>(v);
    for (int u = r.x; u < r.x + r.width; ++u)
      if (o[u] == mask) ++counts[id[u]];
  }
  std::optional<int32_t> best;
  int best_count = 0;
  for (const auto& [id, n] : counts)
    if (n > best_count || (n == best_count && id < *best)) best = id, best_count = n;
  return best;
}

void appendUnique(std::vector<uint16_t>& list, uint16_t id) {
  if (std::find(list.begin(), list.end(), id) == list.end()) list.push_back(id);
}

std::vector<uint16_t> stackProposals(const std::vector<uint16_t>& closed_set,
                                     const std::vector<uint16_t>& caption) {
  std::vector<uint16_t> out;
  for (uint16_t id : closed_set) appendUnique(out, id);
  for (uint16_t id : caption) appendUnique(out, id);
  return out;
}

}  // namespace unilips::fseg
