// Mask overlaps go to the smaller mask, tiny masks are dropped, and crops scale about the box.
#include <gtest/gtest.h>

#include "unilips/fseg/masks.hpp"

using namespace unilips::fseg;

TEST(Masks, SmallerMaskOwnsOverlapAndTinyMasksDrop) {
  const cv::Size size(10, 8);
  cv::Mat big = cv::Mat::zeros(size, CV_8UC1), small = big.clone(), tiny = big.clone();
  big(cv::Rect(0, 0, 10, 8)).setTo(1);    // 80 pixels
  small(cv::Rect(2, 2, 4, 3)).setTo(1);   // 12 pixels, inside big
  tiny(cv::Rect(8, 6, 1, 2)).setTo(255);  // 2 pixels: dropped with min_pixels 3
  const auto r = resolveMasks({big, small, tiny}, size, 3);
  EXPECT_EQ(r.owner.at<int>(3, 3), 1);
  EXPECT_EQ(r.owner.at<int>(0, 0), 0);
  EXPECT_EQ(r.owner.at<int>(7, 8), -1);  // tiny's pixel: dropped, not given back to big
  EXPECT_EQ(r.pixels[0], 80 - 12 - 2);
  EXPECT_EQ(r.pixels[1], 12);
  EXPECT_EQ(r.pixels[2], 0);
  EXPECT_EQ(r.boxes[1], cv::Rect(2, 2, 4, 3));
  EXPECT_TRUE(r.boxes[2].empty());
  // No masks: every pixel outside.
  const auto none = resolveMasks({}, size, 1);
  EXPECT_EQ(cv::countNonZero(none.owner + 1), 0);
  EXPECT_THROW(resolveMasks({big, cv::Mat::zeros(3, 3, CV_8UC1)}, size, 1), std::invalid_argument);
}

TEST(Masks, ScaledBoxAboutTheCentreClippedToTheImage) {
  const cv::Size image(100, 50);
  EXPECT_EQ(scaledBox(cv::Rect(40, 20, 20, 10), 1.0, 1, image), cv::Rect(40, 20, 20, 10));
  EXPECT_EQ(scaledBox(cv::Rect(40, 20, 20, 10), 1.5, 1, image), cv::Rect(35, 18, 30, 15));
  EXPECT_EQ(scaledBox(cv::Rect(40, 20, 20, 10), 2.0, 1, image), cv::Rect(30, 15, 40, 20));
  EXPECT_EQ(scaledBox(cv::Rect(0, 0, 20, 10), 2.0, 1, image), cv::Rect(0, 0, 30, 15));  // clipped
  EXPECT_EQ(scaledBox(cv::Rect(50, 25, 2, 2), 1.0, 8, image), cv::Rect(47, 22, 8, 8));  // grown
}
