#include <gtest/gtest.h>

#include "pgrid/grid_comparison.h"

using namespace digihead;

TEST(GridComparison, ColoursAndSharesWhereTwoSetsDisagree) {
  // 10×4 frames; the ROI (lower half) is rows 2–3.
  cv::Mat a(4, 10, CV_8UC1, cv::Scalar(1));
  cv::Mat b = a.clone();
  b.colRange(6, 10).setTo(2);  // B: unsafe on the right → conflict
  b.at<uchar>(3, 0) = 0;       // B: unannotated there → unsure at 0.9 → differs, no conflict
  PGridSet sa, sb;
  sa.add(0, a);
  sb.add(0, b);
  const GridComparison r = compareGrids(sa, sb, 0, 1, 0.9);
  EXPECT_DOUBLE_EQ(r.differ, 9.0 / 20);
  EXPECT_DOUBLE_EQ(r.conflict, 8.0 / 20);
  EXPECT_EQ(r.image.at<cv::Vec3b>(0, 2), cv::Vec3b(200, 150, 150));  // safe in both
  EXPECT_EQ(r.image.at<cv::Vec3b>(0, 8), cv::Vec3b(255, 0, 255));    // conflict: purple
  EXPECT_EQ(r.image.at<cv::Vec3b>(3, 0), cv::Vec3b(255, 0, 0));      // safe in A only: blue
  EXPECT_EQ(r.labelsB.at<uchar>(3, 0), 0);
  PGridSet other;
  other.add(0, cv::Mat(5, 10, CV_8UC1, cv::Scalar(1)));
  EXPECT_THROW(compareGrids(sa, other, 0, 1, 0.9), std::invalid_argument);
}
