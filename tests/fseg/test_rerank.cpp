// Re-ranking by cosine similarity and the top-k shortlist with its tie rule.
#include <gtest/gtest.h>

#include "unilips/fseg/rerank.hpp"

using namespace unilips::fseg;

TEST(Rerank, CosineScoresIgnoreScale) {
  const cv::Mat text = (cv::Mat_<float>(3, 2) << 1, 0, 0, 2, 1, 1);
  const auto s = cosineScores({3.f, 0.f}, text);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_FLOAT_EQ(s[0], 1.f);
  EXPECT_FLOAT_EQ(s[1], 0.f);
  EXPECT_NEAR(s[2], 0.70710678f, 1e-6);
  EXPECT_FLOAT_EQ(cosineScores({0.f, 0.f}, text)[0], 0.f);
  EXPECT_THROW(cosineScores({1.f, 2.f, 3.f}, text), std::invalid_argument);
}

TEST(Rerank, TopKBestFirstTiesKeepProposalOrder) {
  EXPECT_EQ(topK({0.1f, 0.9f, 0.5f, 0.7f}, 3), (std::vector<int>{1, 3, 2}));
  EXPECT_EQ(topK({0.5f, 0.2f, 0.5f, 0.5f}, 2), (std::vector<int>{0, 2}));
  EXPECT_EQ(topK({0.3f, 0.4f}, 3), (std::vector<int>{1, 0}));  // k clipped
  EXPECT_TRUE(topK({}, 3).empty());
}
