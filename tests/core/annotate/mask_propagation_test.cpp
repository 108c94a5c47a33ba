#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <limits>
#include <stop_token>

#include "annotate/mask_propagation.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::shiftEstimate;

namespace {

// 20 × 4: safe in columns 2–5, unsafe in column 19.
cv::Mat source() {
  cv::Mat m(4, 20, CV_8UC1, cv::Scalar(0));
  m.colRange(2, 6).setTo(1);
  m.col(19).setTo(2);
  return m;
}

// The columns holding `label` in row 0 (every row is the same here).
std::vector<int> columnsOf(const cv::Mat& m, int label) {
  std::vector<int> cols;
  for (int x = 0; x < m.cols; ++x)
    if (m.at<uchar>(0, x) == label) cols.push_back(x);
  return cols;
}

}  // namespace

TEST(MaskPropagation, CarriesEachFrameByTheRoundedSumOfTheDetectedShifts) {
  std::map<int, MovementEstimate> det;
  for (int t = 0; t <= 20; ++t) det[t] = shiftEstimate(t, 5.0);  // lag 2: 2.5 px a frame
  const Propagation p = propagateMask(source(), 3, 3, det, 2, 100, {});
  ASSERT_EQ(p.masks.size(), 3u);
  EXPECT_EQ(p.end.stop, PropagationStop::Count);
  EXPECT_EQ(p.end.carried, 3);
  // Σ = 2.5, 5, 7.5 → 3, 5, 8 px (rounding each step would give 3, 6, 9).
  EXPECT_EQ(p.masks[0].frame, 4);
  EXPECT_EQ(p.masks[0].dx, 3);
  EXPECT_EQ(columnsOf(p.masks[0].mask, 1), (std::vector<int>{5, 6, 7, 8}));
  EXPECT_EQ(p.masks[1].frame, 5);
  EXPECT_EQ(p.masks[1].dx, 5);
  EXPECT_EQ(columnsOf(p.masks[1].mask, 1), (std::vector<int>{7, 8, 9, 10}));
  EXPECT_EQ(p.masks[2].frame, 6);
  EXPECT_EQ(p.masks[2].dx, 8);
  EXPECT_EQ(columnsOf(p.masks[2].mask, 1), (std::vector<int>{10, 11, 12, 13}));
  for (const PropagatedMask& m : p.masks) {
    EXPECT_EQ(cv::countNonZero(m.mask == 2), 0);  // the unsafe column slid out
    EXPECT_EQ(cv::countNonZero(m.mask), 4 * 4);   // what slid in is unannotated
  }
}

TEST(MaskPropagation, MovesLeftAndCarriesUnmovedOverFramesWithoutAnEstimate) {
  std::map<int, MovementEstimate> det;
  det[4] = shiftEstimate(4, -1.0);
  det[5] = shiftEstimate(5, std::numeric_limits<double>::quiet_NaN());
  det[5].flags = kNoEstimate;
  // frame 6 has no entry at all
  det[7] = shiftEstimate(7, -2.0);
  const Propagation p = propagateMask(source(), 3, 4, det, 1, 100, {});
  ASSERT_EQ(p.masks.size(), 4u);
  EXPECT_EQ(p.masks[0].dx, -1);
  EXPECT_EQ(p.masks[1].dx, -1);
  EXPECT_EQ(p.masks[2].dx, -1);
  EXPECT_EQ(p.masks[3].dx, -3);
  EXPECT_EQ(columnsOf(p.masks[3].mask, 1), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(columnsOf(p.masks[3].mask, 2), (std::vector<int>{16}));
}

TEST(MaskPropagation, StopsBeforeTheFirstHandMaskedFrame) {
  std::map<int, MovementEstimate> det;
  for (int t = 0; t <= 20; ++t) det[t] = shiftEstimate(t, 1.0);
  const Propagation p = propagateMask(source(), 3, 10, det, 1, 100, {6, 8});
  ASSERT_EQ(p.masks.size(), 2u);
  EXPECT_EQ(p.masks[1].frame, 5);
  EXPECT_EQ(p.end.stop, PropagationStop::HandMask);
  EXPECT_EQ(p.end.stopFrame, 6);
  EXPECT_EQ(p.end.carried, 2);
}

TEST(MaskPropagation, StopsAtTheDrivesEnd) {
  std::map<int, MovementEstimate> det;
  for (int t = 0; t <= 20; ++t) det[t] = shiftEstimate(t, 1.0);
  const Propagation p = propagateMask(source(), 3, 10, det, 1, 5, {});
  ASSERT_EQ(p.masks.size(), 2u);
  EXPECT_EQ(p.masks[1].frame, 5);
  EXPECT_EQ(p.masks[1].dx, 2);
  EXPECT_EQ(p.end.stop, PropagationStop::DriveEnd);
  EXPECT_EQ(p.end.stopFrame, 5);
  // At the last frame already: nothing to carry.
  EXPECT_TRUE(propagateMask(source(), 5, 10, det, 1, 5, {}).masks.empty());
}

TEST(MaskPropagation, ASinkThatFindsTheFrameTakenStopsThereAndACancelStopsBeforeTheNext) {
  std::map<int, MovementEstimate> det;
  std::vector<int> seen;
  const PropagationEnd taken = propagateMaskInto(source(), 3, 10, det, 1, 100, {}, [&](const PropagatedMask& m) {
    seen.push_back(m.frame);
    return m.frame < 5;
  });
  EXPECT_EQ(seen, (std::vector<int>{4, 5}));
  EXPECT_EQ(taken.stop, PropagationStop::HandMask);
  EXPECT_EQ(taken.stopFrame, 5);
  EXPECT_EQ(taken.carried, 1);

  std::stop_source stop;
  JobControl job;
  job.stop = stop.get_token();
  std::vector<std::size_t> progress;
  job.progress = [&](std::size_t done, std::size_t total) {
    progress.push_back(done);
    EXPECT_EQ(total, 10u);
    if (done == 2) stop.request_stop();
  };
  const Propagation p = propagateMask(source(), 3, 10, det, 1, 100, {}, job);
  EXPECT_EQ(p.masks.size(), 2u);
  EXPECT_EQ(p.end.stop, PropagationStop::Cancelled);
  EXPECT_EQ(p.end.stopFrame, 6);
  EXPECT_EQ(progress, (std::vector<std::size_t>{1, 2}));
}

TEST(MaskPropagation, DetectedShiftBetweenSumsShiftOverLagOfTheFramesAfterFrom) {
  std::map<int, MovementEstimate> det;
  for (int t = 0; t <= 20; ++t) det[t] = shiftEstimate(t, 3.0);
  EXPECT_DOUBLE_EQ(detectedShiftBetween(det, 2, 5, 8), 4.5);  // frames 6, 7, 8
  EXPECT_DOUBLE_EQ(detectedShiftBetween(det, 0, 5, 6), 3.0);  // lag < 1 counts as 1
  EXPECT_DOUBLE_EQ(detectedShiftBetween(det, 2, 8, 5), 0.0);
}
