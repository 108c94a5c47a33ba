#include <gtest/gtest.h>

#include "movement/vector_composition.h"

using namespace digihead;

namespace {
// Figure 24's eleven vectors, as printed.
std::vector<cv::Point2d> figure24() {
  return {{10, 1}, {10, -1}, {8, 2}, {9, 1}, {5, 5}, {10, 0}, {12, 1}, {11, -2}, {10, -1}, {-7, 3}, {12, -1}};
}
std::vector<bool> figure24Kept() { return {true, true, true, true, false, true, true, false, true, false, true}; }
}  // namespace

TEST(VectorComposition, Figure24AsPrinted) {
  const VectorComposition c = composeVectors(figure24());
  EXPECT_NEAR(c.mean.x, 8.18, 0.005);
  EXPECT_NEAR(c.mean.y, 0.73, 0.005);
  EXPECT_NEAR(c.stddev.x, 5.40, 0.005);
  EXPECT_NEAR(c.stddev.y, 2.05, 0.005);  // the sample (n − 1) deviation
  EXPECT_EQ(c.kept, figure24Kept());     // ⟨5,5⟩, ⟨11,−2⟩ and ⟨−7,3⟩ rejected
  EXPECT_EQ(c.keptCount, 8);
  EXPECT_DOUBLE_EQ(c.result.x, 10.125);
  EXPECT_DOUBLE_EQ(c.result.y, 0.25);
}

TEST(VectorComposition, Figure24WithTheTypoGivesThePrintedNumbers) {
  auto v = figure24();
  v[0].x = 11;  // one kept ⟨10,·⟩ read as ⟨11,·⟩ reproduces the printed statistics
  const VectorComposition c = composeVectors(v);
  EXPECT_NEAR(c.mean.x, 8.27, 0.005);
  EXPECT_NEAR(c.mean.y, 0.73, 0.005);
  EXPECT_NEAR(c.stddev.x, 5.44, 0.005);
  EXPECT_NEAR(c.stddev.y, 2.05, 0.005);
  EXPECT_NEAR(c.mean.x + c.stddev.x, 13.71, 0.005);  // the printed upper bound of the x range
  EXPECT_EQ(c.kept, figure24Kept());
  EXPECT_DOUBLE_EQ(c.result.x, 10.25);
  EXPECT_DOUBLE_EQ(c.result.y, 0.25);
}

TEST(VectorComposition, ExactlyOneDeviationAwayIsKept) {
  // x: mean 0, sample deviation exactly 1, so −1 and 1 sit exactly on the bound.
  const VectorComposition c = composeVectors({{-1, 0}, {0, 0}, {1, 0}});
  EXPECT_DOUBLE_EQ(c.stddev.x, 1.0);
  EXPECT_EQ(c.keptCount, 3);
  EXPECT_DOUBLE_EQ(c.result.x, 0.0);
}

TEST(VectorComposition, BlockMovingTheOtherWayIsRejected) {
  std::vector<cv::Point2d> v(20, {12, 0});
  for (int i = 0; i < 5; ++i) v.push_back({-30, 1});  // an oncoming car
  const VectorComposition c = composeVectors(v);
  EXPECT_EQ(c.keptCount, 20);
  EXPECT_DOUBLE_EQ(c.result.x, 12.0);
  EXPECT_DOUBLE_EQ(c.result.y, 0.0);
}

TEST(VectorComposition, EmptyAndSingle) {
  EXPECT_TRUE(std::isnan(composeVectors({}).result.x));
  const VectorComposition one = composeVectors({{3, 4}});
  EXPECT_EQ(one.keptCount, 1);
  EXPECT_DOUBLE_EQ(one.result.x, 3.0);
}
