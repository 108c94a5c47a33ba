#include "pgrid/probability_grid.h"

#include <gtest/gtest.h>

namespace digihead {
namespace {

// Four 3×3 annotations whose per-pixel totals are those of the thesis's
// Figure 38 (0 unannotated, 1 safe, 2 unsafe).
std::vector<cv::Mat> figure37() {
  const unsigned char a[4][9] = {
      {2, 2, 2, 0, 2, 1, 0, 1, 1},
      {2, 2, 2, 0, 1, 1, 0, 1, 1},
      {2, 2, 2, 0, 0, 1, 1, 1, 1},
      {0, 2, 1, 1, 0, 2, 1, 1, 1},
  };
  std::vector<cv::Mat> out;
  for (const auto& m : a) out.push_back(cv::Mat(3, 3, CV_8UC1, const_cast<unsigned char*>(m)).clone());
  return out;
}

ProbabilityGrid figure37Grid() {
  ProbabilityGrid g;
  for (const cv::Mat& m : figure37()) g.add(m);
  return g;
}

TEST(ProbabilityGrid, Figure38Totals) {
  const ProbabilityGrid g = figure37Grid();
  EXPECT_EQ(g.annotations(), 4u);
  // {unsafe, unsure(unannotated), safe} as printed in Figure 38.
  const int totals[9][3] = {{3, 1, 0}, {4, 0, 0}, {3, 0, 1}, {0, 3, 1}, {1, 2, 1}, {1, 0, 3}, {0, 2, 2}, {0, 0, 4}, {0, 0, 4}};
  for (int i = 0; i < 9; ++i) {
    const CellCounts c = g.pixel(i % 3, i / 3);
    EXPECT_EQ(c.unsafe, static_cast<std::uint64_t>(totals[i][0])) << i;
    EXPECT_EQ(c.unannotated, static_cast<std::uint64_t>(totals[i][1])) << i;
    EXPECT_EQ(c.safe, static_cast<std::uint64_t>(totals[i][2])) << i;
  }
}

TEST(ProbabilityGrid, Figure40ExactValues) {
  const ProbabilityGrid g = figure37Grid();
  // Figure 40 prints these rounded to one decimal (reading note 11).
  const double expected[9] = {0.125, 0, 0.25, 0.625, 0.5, 0.75, 0.75, 1, 1};
  const cv::Mat v = cellValues(g.cellCounts(1), CellLayout{g.size(), 1}, GridWeights{});
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(v.at<double>(i / 3, i % 3), expected[i]) << i;
}

TEST(ProbabilityGrid, Figure40ThresholdClasses) {
  // Figure 40's rule "unsafe ≤ .25, safe ≥ .75" is T = 0.75 in our notation.
  const ProbabilityGrid g = figure37Grid();
  const cv::Mat c = classifyCells(g.cellCounts(1), CellLayout{g.size(), 1}, ThresholdRule(0.75), GridWeights{});
  const unsigned char expected[9] = {2, 2, 2, 0, 0, 1, 1, 1, 1};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(c.at<unsigned char>(i / 3, i % 3), expected[i]) << i;
}

TEST(ProbabilityGrid, SizeMismatchIsAnError) {
  ProbabilityGrid g = figure37Grid();
  const cv::Mat four = cv::Mat::ones(4, 4, CV_8UC1);
  try {
    g.add(four);
    FAIL() << "a 4x4 annotation was accepted into a 3x3 grid";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4x4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3x3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(g.annotations(), 4u);  // the grid is unchanged
  EXPECT_THROW(g.add(cv::Mat(3, 3, CV_8UC1, cv::Scalar(3))), std::invalid_argument);
  EXPECT_THROW(g.add(cv::Mat(3, 3, CV_16UC1, cv::Scalar(1))), std::invalid_argument);
}

cv::Mat figure42() {
  // 0.5 = unannotated, 0 = unsafe, 1 = safe.
  const unsigned char m[9] = {0, 2, 2, 0, 1, 1, 1, 1, 1};
  return cv::Mat(3, 3, CV_8UC1, const_cast<unsigned char*>(m)).clone();
}

TEST(ProbabilityGrid, Figure43RegionSummarisation) {
  ProbabilityGrid g;
  g.add(figure42());
  const CellCounts c = g.cell(0, 0, 3);
  EXPECT_EQ(c.unsafe, 2u);
  EXPECT_EQ(c.safe, 5u);
  EXPECT_EQ(c.unannotated, 2u);
  EXPECT_DOUBLE_EQ(cellValue(c, GridWeights{}), 6.0 / 9.0);
  // Exactly 6/9 lies between 0.6666 and 0.6667.
  EXPECT_EQ(ThresholdRule(0.6666).classify(c, GridWeights{}), CellClass::Safe);
  EXPECT_EQ(ThresholdRule(0.6667).classify(c, GridWeights{}), CellClass::Unsure);
}

TEST(ProbabilityGrid, IgnoringUnannotatedGivesFiveSevenths) {
  ProbabilityGrid g;
  g.add(figure42());
  GridWeights w;
  w.countUnannotated = false;
  EXPECT_DOUBLE_EQ(cellValue(g.cell(0, 0, 3), w), 5.0 / 7.0);  // the thesis's "approximately 0.714"
  EXPECT_NEAR(cellValue(g.cell(0, 0, 3), w), 0.714, 0.0005);
}

TEST(ProbabilityGrid, PartialEdgeCells) {
  // 5×3 frame with 2×2 cells: 3 columns × 2 rows, the last column and row partial.
  cv::Mat m(3, 5, CV_8UC1, cv::Scalar(1));
  m.at<unsigned char>(2, 4) = 2;
  ProbabilityGrid g;
  g.add(m);
  const CellLayout layout{g.size(), 2};
  EXPECT_EQ(layout.cols(), 3);
  EXPECT_EQ(layout.rows(), 2);
  const auto cells = g.cellCounts(2);
  ASSERT_EQ(cells.size(), 6u);
  EXPECT_EQ(cells[0].total(), 4u);
  EXPECT_EQ(cells[2].total(), 2u);  // x = 4, y = 0..1
  EXPECT_EQ(cells[5].total(), 1u);  // the corner pixel alone
  EXPECT_EQ(cells[5].unsafe, 1u);
  EXPECT_EQ(cells[4].total(), 2u);
  const cv::Mat expanded = expandCells(classifyCells(cells, layout, ThresholdRule(0.9), GridWeights{}), layout);
  ASSERT_EQ(expanded.size(), cv::Size(5, 3));
  EXPECT_EQ(expanded.at<unsigned char>(2, 4), 2);
  EXPECT_EQ(expanded.at<unsigned char>(2, 3), 1);
}

TEST(ThresholdRule, DecimalsBehaveExactly) {
  const GridWeights w;
  // 49 safe + 1 unsafe = 0.98 exactly: safe at T = 0.98 (inclusive), although
  // 49/50 in binary floating point is not 0.98.
  EXPECT_EQ(ThresholdRule(0.98).classify(CellCounts{49, 1, 0}, w), CellClass::Safe);
  EXPECT_EQ(ThresholdRule(0.98).classify(CellCounts{48, 2, 0}, w), CellClass::Unsure);
  // 1 safe + 49 unsafe = 0.02: unsafe at T = 0.98 (inclusive).
  EXPECT_EQ(ThresholdRule(0.98).classify(CellCounts{1, 49, 0}, w), CellClass::Unsafe);
  EXPECT_EQ(ThresholdRule(0.98).classify(CellCounts{2, 48, 0}, w), CellClass::Unsure);
  // At T = 0.5 everything is classified, and exactly 0.5 is safe.
  EXPECT_EQ(ThresholdRule(0.5).classify(CellCounts{0, 0, 7}, w), CellClass::Safe);
  EXPECT_EQ(ThresholdRule(0.5).classify(CellCounts{1, 2, 0}, w), CellClass::Unsafe);
  EXPECT_EQ(ThresholdRule(0.5).classify(CellCounts{}, w), CellClass::Unsure);  // no data
  EXPECT_THROW(ThresholdRule(0.49), std::invalid_argument);
  EXPECT_THROW(ThresholdRule(1.0), std::invalid_argument);
}

TEST(ThresholdRule, ConfigurableWeights) {
  const GridWeights w = GridWeights::fromDecimals(1, 0, 0.25);
  // (1·1 + 1·0.25)/2 = 0.625
  EXPECT_DOUBLE_EQ(cellValue(CellCounts{1, 0, 1}, w), 0.625);
  EXPECT_EQ(ThresholdRule(0.625).classify(CellCounts{1, 0, 1}, w), CellClass::Safe);
  EXPECT_EQ(ThresholdRule(0.626).classify(CellCounts{1, 0, 1}, w), CellClass::Unsure);
  EXPECT_THROW(GridWeights::fromDecimals(1.5, 0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace digihead
