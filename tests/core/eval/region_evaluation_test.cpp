#include "eval/region_evaluation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace digihead {
namespace {

cv::Mat rows(std::initializer_list<std::initializer_list<int>> r) {
  cv::Mat m(static_cast<int>(r.size()), static_cast<int>(r.begin()->size()), CV_8UC1);
  int y = 0;
  for (const auto& row : r) {
    int x = 0;
    for (int v : row) m.at<unsigned char>(y, x++) = static_cast<unsigned char>(v);
    ++y;
  }
  return m;
}

TEST(RegionEvaluation, LowerHalfOnlyWithKnownValues) {
  // 4×4: the upper two rows are outside the default region of interest and
  // are deliberately all wrong.
  const cv::Mat gold = rows({{2, 2, 2, 2}, {2, 2, 2, 2}, {1, 1, 0, 2}, {1, 1, 0, 0}});
  const cv::Mat pred = rows({{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 2, 1, 0}, {0, 1, 2, 1}});
  const RegionScore s = evaluateRegions(pred, gold);
  EXPECT_EQ(s.roiPixels, 8u);
  EXPECT_EQ(s.goldPixels, 5u);       // 1 1 _ 2 / 1 1 _ _
  EXPECT_EQ(s.classified, 3u);       // (0,2), (1,2), (1,3)
  EXPECT_EQ(s.correct, 2u);          // (0,2) and (1,3)
  EXPECT_EQ(s.silentPixels, 3u);
  EXPECT_EQ(s.silentAnnotated, 3u);  // (2,2), (2,3), (3,3)
  EXPECT_DOUBLE_EQ(s.completeness(), 0.6);
  EXPECT_DOUBLE_EQ(s.accuracy(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.silentAnnotatedShare(), 1.0);
}

TEST(RegionEvaluation, ConfigurableRegionAndSums) {
  const cv::Mat gold = rows({{1, 2}, {1, 2}});
  const cv::Mat pred = rows({{1, 1}, {0, 0}});
  RegionOfInterest whole;
  whole.top = 0;
  RegionScore s = evaluateRegions(pred, gold, whole);
  EXPECT_EQ(s.goldPixels, 4u);
  EXPECT_EQ(s.classified, 2u);
  EXPECT_EQ(s.correct, 1u);
  s += evaluateRegions(pred, gold, whole);
  EXPECT_EQ(s.goldPixels, 8u);
  EXPECT_DOUBLE_EQ(s.accuracy(), 0.5);
  EXPECT_TRUE(std::isnan(evaluateRegions(pred, gold).accuracy()));  // lower row: nothing classified
  EXPECT_DOUBLE_EQ(evaluateRegions(pred, gold).completeness(), 0.0);
  RegionOfInterest bad;
  bad.top = 0.7;
  bad.bottom = 0.6;
  EXPECT_THROW(evaluateRegions(pred, gold, bad), std::invalid_argument);
  EXPECT_THROW(evaluateRegions(pred, rows({{1, 2, 1}})), std::invalid_argument);
  EXPECT_EQ(RegionOfInterest{}.rect({640, 480}), cv::Rect(0, 240, 640, 240));
}

}  // namespace
}  // namespace digihead
