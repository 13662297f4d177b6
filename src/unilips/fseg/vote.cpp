#include "unilips/fseg/vote.hpp"

#include <algorithm>
#include <stdexcept>

namespace unilips::fseg {

MaskVote voteInMask(const cv::Mat& best, const cv::Mat& owner, int mask, int num_classes) {
  if (best.type() != CV_32SC1 || owner.type() != CV_32SC1 || best.size() != owner.size())
    throw std::invalid_argument("voteInMask: best and owner must be CV_32SC1 of one size");
  MaskVote v;
  v.counts.assign(std::max(num_classes, 0), 0);
  for (int r = 0; r < best.rows; ++r) {
    const int* b = best.ptr<int>(r);
    const int* o = owner.ptr<int>(r);
    for (int c = 0; c < best.cols; ++c)
      if (o[c] == mask && b[c] >= 0 && b[c] < num_classes) ++v.counts[b[c]];
  }
  int most = 0;
  for (int k = 0; k < num_classes; ++k)
    if (v.counts[k] > most) most = v.counts[k], v.winner = k;
  return v;
}

cv::Mat closedSetVote(const std::vector<cv::Mat>& labels) {
  if (labels.empty()) throw std::invalid_argument("closedSetVote: no label maps");
  for (const auto& l : labels)
    if (l.type() != CV_16UC1 || l.size() != labels.front().size())
      throw std::invalid_argument("closedSetVote: label maps must be CV_16UC1 of one size");
  if (labels.size() == 1) return labels.front().clone();
  cv::Mat out(labels.front().size(), CV_16UC1);
  const std::size_t n = labels.size();
  std::vector<const uint16_t*> rows(n);
  for (int r = 0; r < out.rows; ++r) {
    for (std::size_t i = 0; i < n; ++i) rows[i] = labels[i].ptr<uint16_t>(r);
    uint16_t* o = out.ptr<uint16_t>(r);
    for (int c = 0; c < out.cols; ++c) {
      // n is small (3 in the paper): count agreements pairwise; the first maximum wins.
      std::size_t best = 0, best_votes = 0;
      for (std::size_t i = 0; i < n; ++i) {
        std::size_t votes = 0;
        for (std::size_t j = 0; j < n; ++j) votes += rows[j][c] == rows[i][c];
        if (votes > best_votes) best = i, best_votes = votes;
      }
      o[c] = rows[best][c];
    }
  }
  return out;
}

}  // namespace unilips::fseg
