#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "annotate/review_order.h"

using namespace digihead;

TEST(RegionDoubt, IsTheShareOfPixelsNearAnEvenChance) {
  cv::Mat c(10, 10, CV_8UC1, cv::Scalar(255));  // all sure safe
  EXPECT_DOUBLE_EQ(regionDoubt(c, 0.25), 0.0);
  c.rowRange(0, 3).setTo(128);  // 30 pixels at P = 0.502
  c.rowRange(3, 4).setTo(0);    // sure unsafe
  c.rowRange(4, 5).setTo(190);  // P = 0.745: just inside a band of 0.25
  EXPECT_DOUBLE_EQ(regionDoubt(c, 0.25), 0.4);
  EXPECT_DOUBLE_EQ(regionDoubt(c, 0.2), 0.3);
  EXPECT_DOUBLE_EQ(regionDoubt(cv::Mat(), 0.25), 0.0);
}

TEST(ReviewOrder, PutsTheMostDoubtfulFirstAndLeavesHandFramesOut) {
  ReviewOrderOptions o;
  o.farFrames = 10;
  const std::vector<FrameEvidence> evidence = {
      {0, 0.0, 1.0},   // hand-painted: left out
      {2, 0.0, 1.0},   // sure, near the hand frame
      {5, 0.8, 1.0},   // unsure regions
      {6, 0.0, 0.2},   // unsure movement
      {8, 0.0, std::nullopt},  // no movement estimate at all
      {30, 0.0, 1.0},  // far from any hand frame
  };
  const std::vector<FrameDoubt> q = reviewOrder(evidence, {0}, o);
  ASSERT_EQ(q.size(), 5u);
  // 8: 0.25·1 + 0.25·0.8 = 0.45; 5: 0.5·0.8 + 0.25·0.5 = 0.525; 6: 0.25·0.8 + 0.25·0.6 = 0.35;
  // 30: 0.25·1 = 0.25; 2: 0.25·0.2 = 0.05.
  EXPECT_EQ(q[0].frame, 5);
  EXPECT_NEAR(q[0].score, 0.525, 1e-12);
  EXPECT_EQ(q[1].frame, 8);
  EXPECT_DOUBLE_EQ(q[1].movement, 1.0);
  EXPECT_EQ(q[2].frame, 6);
  EXPECT_EQ(q[3].frame, 30);
  EXPECT_DOUBLE_EQ(q[3].distance, 1.0);
  EXPECT_EQ(q[4].frame, 2);
  EXPECT_NEAR(q[4].distance, 0.2, 1e-12);
}

TEST(ReviewOrder, WithoutHandFramesEveryFrameIsFarAndTiesKeepFrameOrder) {
  const std::vector<FrameDoubt> q = reviewOrder({{4, 0.1, 0.5}, {1, 0.1, 0.5}, {3, 0.3, 0.5}}, {});
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q[0].frame, 3);
  EXPECT_EQ(q[1].frame, 1);
  EXPECT_EQ(q[2].frame, 4);
  for (const FrameDoubt& d : q) EXPECT_DOUBLE_EQ(d.distance, 1.0);
}
