#include "eval/sweep.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

// An 8×4 drive with two hand-annotated Center frames. Lower half:
// frame 3 all safe; frame 6 left half safe, right half unsafe.
struct TinyDrive {
  test::TempDir dir;
  TinyDrive() { test::writeTwoFrameDrive(dir.path()); }
};

SweepOptions options() {
  SweepOptions o;
  o.cell = 1;
  o.thresholds = {0.5, 0.9};
  o.subsamples = {0.5, 1.0};
  o.repeats = 3;
  o.modes = {GridMode::Thesis};
  return o;
}

SweepData load(const TinyDrive& d, const SweepOptions& o) {
  const MovementDots dots = AnnotationStore(d.dir / "annotations").readMovement();
  const FrameShifts shifts = shiftsFromDots(dots, {8, 4});
  SweepTrainDrive train{d.dir.path(), d.dir / "annotations", shifts, {}};
  SweepTestDrive test{d.dir.path(), d.dir / "annotations", d.dir / "annotations", shifts, {}};
  return SweepData::load({train}, {test}, o, {});
}

const SweepPoint& point(const SweepResult& r, const std::string& protocol, double subsample, double threshold) {
  for (const SweepPoint& p : r.points)
    if (p.protocol == protocol && p.subsample == subsample && p.threshold == threshold) return p;
  throw std::runtime_error("no such point");
}

TEST(Sweep, ThesisAndHonestProtocolsOnTinyDrive) {
  TinyDrive d;
  const SweepOptions o = options();
  const SweepData data = load(d, o);
  ASSERT_EQ(data.trainFrames().size(), 2u);
  ASSERT_EQ(data.testFrames().size(), 2u);
  EXPECT_TRUE(data.overlap());
  const SweepResult r = runSweep(data, o);
  // r = 1: grid lower-left 1.0, lower-right 0.5.
  EXPECT_DOUBLE_EQ(point(r, "thesis", 1.0, 0.9).completeness.mean, 0.5);
  EXPECT_DOUBLE_EQ(point(r, "thesis", 1.0, 0.9).accuracy.mean, 1.0);
  EXPECT_DOUBLE_EQ(point(r, "thesis", 1.0, 0.5).completeness.mean, 1.0);  // 0.5 counts as safe at T = 0.5
  EXPECT_DOUBLE_EQ(point(r, "thesis", 1.0, 0.5).accuracy.mean, 0.75);
  EXPECT_DOUBLE_EQ(point(r, "thesis", 1.0, 0.5).accuracy.std, 0.0);
  // Honest at r = 1 leaves no frame out: n/a, not a number.
  EXPECT_TRUE(std::isnan(point(r, "honest", 1.0, 0.9).accuracy.mean));
  EXPECT_EQ(point(r, "honest", 1.0, 0.9).accuracy.n, 0);
  // Honest at r = 0.5: one frame builds the grid, the other is scored: always 50%.
  EXPECT_DOUBLE_EQ(point(r, "honest", 0.5, 0.9).accuracy.mean, 0.5);
  EXPECT_DOUBLE_EQ(point(r, "honest", 0.5, 0.9).completeness.mean, 1.0);
  EXPECT_EQ(point(r, "honest", 0.5, 0.9).accuracy.n, 3);
  // JSON carries the documented keys.
  const auto j = r.toJson();
  ASSERT_TRUE(j["points"].is_array());
  EXPECT_EQ(j["points"][0]["protocol"], "thesis");
  EXPECT_TRUE(j["points"][0].contains("accuracy_std"));
  EXPECT_TRUE(j["points"][0].contains("mode"));
}

TEST(Sweep, AccuracyAtEqualCompletenessInterpolates) {
  TinyDrive d;
  const SweepOptions o = options();
  const SweepData data = load(d, o);
  SweepEvaluator ev(data, o);
  const auto grids = ev.classGrids(ev.sumTraining({0, 1}), GridMode::Thesis, 0);
  const AccuracyCurve c = ev.curve(grids, ev.sumGold({}));
  EXPECT_DOUBLE_EQ(c.gold, 32);    // 2 frames × 16 lower-half pixels
  ASSERT_EQ(c.points.size(), 2u);  // confidence 1 (16 px, 16 right), then 0.5 (16 px, 8 right)
  EXPECT_DOUBLE_EQ(c.points[0].classified, 16);
  EXPECT_DOUBLE_EQ(c.points[1].correct, 24);
  EXPECT_DOUBLE_EQ(c.accuracyAt(0.5), 1.0);
  EXPECT_DOUBLE_EQ(c.accuracyAt(0.75), 10.0 / 12.0);
  EXPECT_DOUBLE_EQ(c.accuracyAt(1.0), 0.75);
  // The curve agrees with the threshold rule at its vertices.
  const SweepTally t = ev.evaluate(grids, ev.sumGold({}), ThresholdRule(0.5));
  EXPECT_DOUBLE_EQ(t.classified, c.points.back().classified);
  EXPECT_DOUBLE_EQ(t.correct, c.points.back().correct);
}

TEST(Sweep, GoldFromAnotherStoreAndSingleMode) {
  TinyDrive d;
  // Truth says the whole lower half of frame 6 is safe too.
  const AnnotationStore truth(d.dir / "truth");
  cv::Mat t(4, 8, CV_8UC1, cv::Scalar(2));
  t(cv::Rect(0, 2, 8, 2)).setTo(1);
  truth.writeMask(3, t);
  truth.writeMask(6, t);
  SweepOptions o = options();
  o.modes = {GridMode::Single};
  const MovementDots dots = AnnotationStore(d.dir / "annotations").readMovement();
  const FrameShifts shifts = shiftsFromDots(dots, {8, 4});
  const SweepData data = SweepData::load({{d.dir.path(), d.dir / "annotations", shifts, {}}},
                                         {{d.dir.path(), d.dir / "annotations", d.dir / "truth", shifts, {}}}, o, {});
  const SweepResult r = runSweep(data, o);
  // At T = 0.5 every gold pixel (16 safe) is classified safe.
  EXPECT_DOUBLE_EQ(point(r, "thesis", 1.0, 0.5).accuracy.mean, 1.0);
  EXPECT_EQ(r.points.front().mode, GridMode::Single);
}

TEST(Sweep, AFrameScoredAgainstTheMasksItTrainsFromSharesItsCountsAndAnotherGoldIsReadAgain) {
  TinyDrive d;
  const SweepOptions o = options();
  const SweepData same = load(d, o);  // annotations train and are the gold
  ASSERT_EQ(same.testFrames().size(), 2u);
  for (const SweepData::TestFrame& tf : same.testFrames()) {
    ASSERT_GE(tf.trainIndex, 0);
    const SweepData::TrainFrame& train = same.trainFrames()[static_cast<std::size_t>(tf.trainIndex)];
    EXPECT_TRUE(tf.gold.sharesRunsWith(train.roiCounts)) << tf.frame;
  }
  // Lower half (the ROI, 16 px): frame 3 all safe, frame 6 half and half.
  EXPECT_EQ(same.testFrames()[0].gold.totalSafe(), 16u);
  EXPECT_EQ(same.testFrames()[1].gold.totalSafe(), 8u);
  EXPECT_EQ(same.testFrames()[1].gold.totalUnsafe(), 8u);
  // Gold from another folder is its own: truth says frame 6's lower half is all safe.
  cv::Mat t(4, 8, CV_8UC1, cv::Scalar(2));
  t(cv::Rect(0, 2, 8, 2)).setTo(1);
  AnnotationStore(d.dir / "truth").writeMask(3, t);
  AnnotationStore(d.dir / "truth").writeMask(6, t);
  const FrameShifts shifts = shiftsFromDots(AnnotationStore(d.dir / "annotations").readMovement(), {8, 4});
  const SweepData other = SweepData::load({{d.dir.path(), d.dir / "annotations", shifts, {}}},
                                          {{d.dir.path(), d.dir / "annotations", d.dir / "truth", shifts, {}}}, o, {});
  for (const SweepData::TestFrame& tf : other.testFrames()) {
    ASSERT_GE(tf.trainIndex, 0);
    EXPECT_FALSE(tf.gold.sharesRunsWith(other.trainFrames()[static_cast<std::size_t>(tf.trainIndex)].roiCounts)) << tf.frame;
    EXPECT_EQ(tf.gold.totalSafe(), 16u) << tf.frame;
  }
}

}  // namespace
}  // namespace digihead
