#include <gtest/gtest.h>

#include "drive/annotation_store.h"
#include "eval/sweep_drives.h"
#include "test_support.h"

using namespace digihead;

namespace {

// A 12-frame drive, every 2nd frame masked with a dot (classes vary), truth masks on every frame.
std::filesystem::path makeDrive(const digihead::test::TempDir& tmp) {
  const auto dir = tmp / "d";
  digihead::test::writeImageDrive(dir, 0, 12, cv::Size(40, 20));
  AnnotationStore hand(dir / "annotations"), truth(dir / "truth");
  MovementDots dots;
  for (int f = 0; f < 12; ++f) {
    cv::Mat m(20, 40, CV_8UC1, cv::Scalar(0));
    m.colRange(0, 10 + f).setTo(1);
    m.colRange(30, 40).setTo(2);
    truth.writeMask(f, m);
    if (f % 2 == 0) {
      hand.writeMask(f, m);
      dots.set({f, 19.5 + (f % 3) * 2, 10, {}});
    }
  }
  hand.writeMovement(dots);
  return dir;
}

}  // namespace

TEST(SweepDrives, DescribesTrainAndTestDrivesFromNamedSources) {
  digihead::test::TempDir tmp;
  const Drive d = Drive::open(makeDrive(tmp));
  SweepSources s;
  s.trainClasses = s.testClasses = HandDots{};
  const SweepTrainDrive t = sweepTrainDrive(d, s);
  EXPECT_EQ(t.store, d.annotationsDir());
  EXPECT_EQ(t.classShifts.size(), 6u);
  const SweepTestDrive g = sweepTestDrive(d, s);
  EXPECT_EQ(g.gold, d.annotationsDir());
  EXPECT_EQ(g.framesFrom, d.annotationsDir());
  s.gold = MaskSource::Truth;
  s.testFrames = TestFrames::All;
  s.trainMasks = MaskSource::Truth;
  EXPECT_EQ(sweepTrainDrive(d, s).store, d.truthDir());
  EXPECT_EQ(sweepTestDrive(d, s).framesFrom, d.truthDir());
  // The names are parsed where a person gives them: a wrong one never gets this far.
  EXPECT_THROW(parseMaskSource("elsewhere"), std::invalid_argument);
  EXPECT_THROW(parseTestFrames("some"), std::invalid_argument);
  EXPECT_EQ(parseTestFrames(testFramesName(TestFrames::All)), TestFrames::All);
}

TEST(SweepDrives, PointEvaluatorGivesRunSweepsNumbersForEveryPoint) {
  digihead::test::TempDir tmp;
  const Drive d = Drive::open(makeDrive(tmp));
  SweepSources s;
  s.trainClasses = s.testClasses = HandDots{};
  SweepOptions o;
  o.cell = 4;
  o.repeats = 3;
  o.thresholds = {0.5, 0.62, 0.9};
  o.subsamples = {0.2, 0.5, 1.0};
  const SweepData data = SweepData::load({sweepTrainDrive(d, s)}, {sweepTestDrive(d, s)}, o);
  const SweepResult r = runSweep(data, o);
  SweepPointEvaluator ev(data, o);
  int compared = 0;
  for (const SweepPoint& p : r.points) {
    if (p.protocol != "thesis") continue;
    const SweepPointEvaluator::Point q = ev.evaluate(p.subsample, p.threshold);
    EXPECT_EQ(q.accuracy.n, p.accuracy.n);
    EXPECT_DOUBLE_EQ(q.accuracy.mean, p.accuracy.mean) << p.subsample << " " << p.threshold;
    EXPECT_DOUBLE_EQ(q.completeness.mean, p.completeness.mean);
    EXPECT_DOUBLE_EQ(q.completeness.std, p.completeness.std);
    ++compared;
  }
  EXPECT_EQ(compared, 9);
  EXPECT_THROW(ev.evaluate(0.0, 0.9), std::invalid_argument);
  EXPECT_THROW(ev.evaluate(0.5, 0.4), std::invalid_argument);
}
