// Proposal stacking: the most frequent class per segmenter inside the mask, then caption classes.
#include <gtest/gtest.h>

#include "unilips/fseg/proposals.hpp"

using namespace unilips::fseg;

TEST(Proposals, MostFrequentIdInsideTheMaskOnly) {
  cv::Mat ids(4, 6, CV_32SC1, cv::Scalar(7)), owner(4, 6, CV_32SC1, cv::Scalar(-1));
  owner(cv::Rect(0, 0, 3, 4)).setTo(2);  // mask 2: left half, 12 pixels
  ids(cv::Rect(0, 0, 3, 2)).setTo(5);    // 6 pixels of 5, 6 of 7 -> tie -> smaller id 5
  ids(cv::Rect(3, 0, 3, 4)).setTo(9);    // outside the mask: never counted
  EXPECT_EQ(mostFrequentId(ids, owner, 2, cv::Rect(0, 0, 6, 4)), 5);
  ids.at<int>(3, 0) = 7, ids.at<int>(0, 0) = 7;  // now 5 x 5, 7 x 7
  EXPECT_EQ(mostFrequentId(ids, owner, 2, cv::Rect(0, 0, 3, 4)), 7);
  EXPECT_FALSE(mostFrequentId(ids, owner, 1, cv::Rect(0, 0, 6, 4)).has_value());
  EXPECT_THROW(mostFrequentId(cv::Mat(4, 6, CV_16UC1), owner, 2, cv::Rect(0, 0, 6, 4)),
               std::invalid_argument);
}

TEST(Proposals, StackKeepsSegmenterOrderThenCaptionEachOnce) {
  EXPECT_EQ(stackProposals({10, 18, 10}, {13, 18, 30}), (std::vector<uint16_t>{10, 18, 13, 30}));
  EXPECT_EQ(stackProposals({40}, {}), (std::vector<uint16_t>{40}));
}
