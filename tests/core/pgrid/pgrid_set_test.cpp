#include "pgrid/pgrid_set.h"

#include <fstream>

#include <gtest/gtest.h>

#include "common/error.h"
#include "pgrid/frame_subsample.h"
#include "test_support.h"

namespace digihead {
namespace {

cv::Mat filled(cv::Size s, unsigned char v) { return cv::Mat(s, CV_8UC1, cv::Scalar(v)); }

TEST(PGridSet, FallbackToNearestClassWithAGrid) {
  PGridSet set;
  const cv::Size s(4, 2);
  set.add(0, filled(s, 1));   // Center: safe
  set.add(3, filled(s, 2));   // Right3: unsafe
  set.add(-2, filled(s, 0));  // Left2: unannotated
  EXPECT_EQ(set.servingClass(0), 0);
  EXPECT_EQ(set.servingClass(1), 0);   // Right1: Center (1 away) beats Right3 (2 away)
  EXPECT_EQ(set.servingClass(2), 3);   // Right2: Right3 (1) beats Center (2)
  EXPECT_EQ(set.servingClass(-1), 0);  // Left1: Center and Left2 both 1 away → nearer Center wins
  EXPECT_EQ(set.servingClass(-6), -2);
  EXPECT_EQ(set.servingClass(6), 3);
  const auto cells = set.effectiveCells(2, 2);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0].unsafe, 4u);
  EXPECT_EQ(PGridSet().servingClass(0), std::nullopt);
  EXPECT_EQ(PGridSet().effectiveCells(0, 1).size(), 0u);  // empty set: no size yet
}

TEST(PGridSet, ModesSingleAndShrink) {
  PGridSet set;
  const cv::Size s(1, 1);
  set.add(0, filled(s, 1));
  set.add(0, filled(s, 1));
  set.add(0, filled(s, 1));
  set.add(2, filled(s, 2));  // one unsafe frame of Right2
  set.setMode(GridMode::Single);
  CellCounts c = set.effectiveCells(2, 1)[0];
  EXPECT_EQ(c.safe, 3u);
  EXPECT_EQ(c.unsafe, 1u);
  // Shrink with k = 2: own (0 safe, 1 unsafe)·4 + pooled (3, 1)·2 → value 6/12 = 0.5.
  set.setMode(GridMode::Shrink, 2);
  c = set.effectiveCells(2, 1)[0];
  EXPECT_EQ(c.safe, 6u);
  EXPECT_EQ(c.unsafe, 6u);
  EXPECT_DOUBLE_EQ(cellValue(c, GridWeights{}), 0.5);
  // A class with no frames gets the pooled grid in Shrink mode.
  c = set.effectiveCells(-4, 1)[0];
  EXPECT_EQ(c.safe, 3u);
  EXPECT_EQ(c.unsafe, 1u);
  // k = 0 is Thesis.
  set.setMode(GridMode::Shrink, 0);
  EXPECT_EQ(set.effectiveCells(2, 1)[0].safe, 0u);
  EXPECT_EQ(gridModeFromName("shrink"), GridMode::Shrink);
  EXPECT_THROW(gridModeFromName("bogus"), std::invalid_argument);
}

TEST(PGridSet, SizeMismatchLeavesSetUnchanged) {
  PGridSet set;
  set.add(0, filled({3, 3}, 1));
  EXPECT_THROW(set.add(1, filled({4, 4}, 1)), std::invalid_argument);
  EXPECT_TRUE(set.grid(1).empty());
  EXPECT_EQ(set.pooled().annotations(), 1u);
}

TEST(PGridSet, SaveLoadRoundTrip) {
  test::TempDir dir;
  PGridSet set;
  cv::Mat m(5, 7, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(0, 3, 7, 2)).setTo(1);
  m.at<unsigned char>(0, 0) = 2;
  for (int i = 0; i < 3; ++i) set.add(0, m);
  set.add(-5, filled({7, 5}, 2));
  set.setMode(GridMode::Shrink, 7);
  set.save(dir / "g.pgrids");
  const PGridSet back = PGridSet::load(dir / "g.pgrids");
  EXPECT_EQ(back.size(), cv::Size(7, 5));
  EXPECT_EQ(back.mode(), GridMode::Shrink);
  EXPECT_EQ(back.shrinkFrames(), 7u);
  EXPECT_EQ(back.grid(0).annotations(), 3u);
  EXPECT_EQ(back.grid(-5).annotations(), 1u);
  EXPECT_TRUE(back.grid(1).empty());
  EXPECT_EQ(back.pooled().annotations(), 4u);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      EXPECT_EQ(back.grid(0).pixel(x, y).safe, set.grid(0).pixel(x, y).safe);
      EXPECT_EQ(back.grid(0).pixel(x, y).unsafe, set.grid(0).pixel(x, y).unsafe);
    }
  // A wrong version is a clear error naming the file.
  std::string text = test::readText(dir / "g.pgrids");
  const auto pos = text.find("\"version\":1");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 11, "\"version\":9");
  test::writeText(dir / "bad.pgrids", text);
  try {
    PGridSet::load(dir / "bad.pgrids");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 9"), std::string::npos) << e.what();
  }
  test::writeText(dir / "trunc.pgrids", test::readText(dir / "g.pgrids").substr(0, 300));
  EXPECT_THROW(PGridSet::load(dir / "trunc.pgrids"), InputError);
}

TEST(PGridSet, RenderColoursAsFigure36) {
  cv::Mat v(1, 4, CV_64FC1);
  v.at<double>(0, 0) = 0;
  v.at<double>(0, 1) = 0.5;
  v.at<double>(0, 2) = 1;
  v.at<double>(0, 3) = std::numeric_limits<double>::quiet_NaN();
  const cv::Mat img = renderValues(v);
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));      // red (BGR)
  EXPECT_EQ(img.at<cv::Vec3b>(0, 1), cv::Vec3b(128, 0, 128));    // purple
  EXPECT_EQ(img.at<cv::Vec3b>(0, 2), cv::Vec3b(255, 0, 0));      // blue
  EXPECT_EQ(img.at<cv::Vec3b>(0, 3), cv::Vec3b(0, 0, 0));
  const cv::Mat conf = confidenceImage(v);
  EXPECT_EQ(conf.at<unsigned char>(0, 1), 128);
  EXPECT_EQ(conf.at<unsigned char>(0, 2), 255);
}

TEST(FrameSubsample, SeededPerClassCeiling) {
  std::map<MovementClass, std::vector<std::size_t>> byClass;
  for (std::size_t i = 0; i < 10; ++i) byClass[0].push_back(i);
  for (std::size_t i = 10; i < 13; ++i) byClass[2].push_back(i);
  byClass[-1] = {13};
  const auto a = subsampleByClass(byClass, 0.7, 42);
  EXPECT_EQ(a.at(0).size(), 7u);   // ⌈0.7·10⌉ = 7, not 8
  EXPECT_EQ(a.at(2).size(), 3u);   // ⌈2.1⌉
  EXPECT_EQ(a.at(-1).size(), 1u);
  for (std::size_t i : a.at(2)) EXPECT_GE(i, 10u);  // drawn within its class
  EXPECT_EQ(subsampleByClass(byClass, 0.05, 1).at(0).size(), 1u);  // at least one
  EXPECT_EQ(a, subsampleByClass(byClass, 0.7, 42));                 // seeded
  bool differs = false;
  for (std::uint64_t s = 1; s < 10 && !differs; ++s) differs = subsampleByClass(byClass, 0.5, s).at(0) != subsampleByClass(byClass, 0.5, 0).at(0);
  EXPECT_TRUE(differs);
  // Adding a class does not change another class's draw.
  auto more = byClass;
  more[5] = {20, 21, 22};
  EXPECT_EQ(subsampleByClass(more, 0.5, 3).at(0), subsampleByClass(byClass, 0.5, 3).at(0));
  EXPECT_EQ(subsampleSize(10, 1.0), 10u);
  EXPECT_THROW(subsampleSize(10, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace digihead
