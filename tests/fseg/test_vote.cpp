// The majority vote inside a mask with its tie rule, and the closed-set vote outside masks.
#include <gtest/gtest.h>

#include "unilips/fseg/vote.hpp"

using namespace unilips::fseg;

TEST(Vote, MostPixelsWinTiesGoToTheHigherRankedEntry) {
  cv::Mat best(2, 5, CV_32SC1, cv::Scalar(1)), owner(2, 5, CV_32SC1, cv::Scalar(4));
  best.at<int>(0, 0) = 2, best.at<int>(0, 1) = 2;  // entry 1: 8 pixels, entry 2: 2
  auto v = voteInMask(best, owner, 4, 3);
  EXPECT_EQ(v.winner, 1);
  EXPECT_EQ(v.counts, (std::vector<int>{0, 8, 2}));
  // Pixels of other masks do not vote.
  owner(cv::Rect(2, 0, 3, 2)).setTo(5);  // leaves 4 pixels of mask 4: 2 x entry 2, 2 x entry 1
  v = voteInMask(best, owner, 4, 3);
  EXPECT_EQ(v.counts, (std::vector<int>{0, 2, 2}));
  EXPECT_EQ(v.winner, 1);  // tie -> the lower index (ranked higher by the image-text scorer)
  EXPECT_EQ(voteInMask(best, owner, 9, 3).winner, -1);
}

TEST(Vote, ClosedSetMajorityTiesToTheEarliestSegmenter) {
  auto map = [](std::initializer_list<uint16_t> v) {
    return cv::Mat(
        cv::Mat_<uint16_t>(1, static_cast<int>(v.size()), std::vector(v).data()).clone());
  };
  const cv::Mat a = map({40, 40, 10, 70}), b = map({48, 50, 18, 72}), c = map({48, 40, 13, 0});
  const cv::Mat out = closedSetVote({a, b, c});
  EXPECT_EQ(out.at<uint16_t>(0, 0), 48);  // b and c agree
  EXPECT_EQ(out.at<uint16_t>(0, 1), 40);  // a and c agree
  EXPECT_EQ(out.at<uint16_t>(0, 2), 10);  // all differ -> the first segmenter
  EXPECT_EQ(out.at<uint16_t>(0, 3), 70);
  EXPECT_THROW(closedSetVote({}), std::invalid_argument);
}
