#include "eval/review_curve.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "eval/appearance_evaluation.h"
#include "pgrid/class_source.h"
#include "test_support.h"

namespace digihead {
namespace {

// Four 20×20 frames, all dotted at the centre (class Center). Frames 0 and 1:
// left half safe, right half unsafe; frames 2 and 3: all safe. With 5-px
// cells and the whole frame as ROI every figure below is worked out by hand.
void writeHalvesDrive(const std::filesystem::path& dir, cv::Size size = {20, 20}) {
  test::writeImageDrive(dir, 0, 4, size);
  std::string dots = "frame,dot_x,dot_y\n";
  for (int f = 0; f < 4; ++f) {
    cv::Mat mask(size, CV_8UC1, cv::Scalar(kSafe));
    if (f < 2) mask(cv::Rect(size.width / 2, 0, size.width / 2, size.height)).setTo(kUnsafe);
    AnnotationStore(dir / "annotations").writeMask(f, mask);
    dots += std::to_string(f) + "," + std::to_string((size.width - 1) / 2.0) + "," + std::to_string((size.height - 1) / 2.0) + "\n";
  }
  test::writeText(dir / "annotations" / "movement.csv", dots);
}

struct Simulation {
  std::vector<SweepTrainDrive> train;
  std::vector<SweepTestDrive> test;
  SweepOptions sweep;
  std::optional<SweepData> data;

  explicit Simulation(const std::filesystem::path& dir) {
    const Drive d = Drive::open(dir);
    const FrameShifts dots = handDotShifts(d);
    train = {{d.dir(), dir / "annotations", dots, {}}};
    test = {{d.dir(), dir / "annotations", dir / "annotations", dots, {}}};
    sweep.cell = 5;
    sweep.roi.top = 0;
    data = SweepData::load(train, test, sweep);
  }
  ReviewCurves run(const ReviewCurveOptions& o) const { return runReviewCurves(*data, train, test, sweep, o); }
};

ReviewCurveOptions gridOptions() {
  ReviewCurveOptions o;
  o.annotator = Annotator::Grid;
  o.gridMode = GridMode::Single;
  o.orders = {ReviewOrderKind::Doubt, ReviewOrderKind::Sequential};
  o.maxHandFrames = 4;
  o.completenessLevels = {0.7, 0.8};
  o.targetAccuracy = 0.97;
  o.targetCompleteness = 0.7;
  return o;
}

TEST(ReviewCurve, GridsOnAHandWorkedDrive) {
  test::TempDir dir;
  writeHalvesDrive(dir / "d");
  const Simulation sim(dir / "d");
  const ReviewCurves r = sim.run(gridOptions());
  EXPECT_EQ(r.frames, 4u);
  EXPECT_EQ(r.pool, 4u);
  ASSERT_EQ(r.curves.size(), 2u);
  const ReviewCurve& doubt = r.curves[0];
  const ReviewCurve& seq = r.curves[1];
  ASSERT_EQ(doubt.points.size(), 4u);

  // Step 1, both orders: the middle frame (2, all safe). Its grid says safe
  // everywhere with certainty; frames 0 and 1 lose their right halves: auto
  // 1,200 px classified, 800 correct; the hand frame's 400 px first. At 70 %
  // (1,120 px): 400 + 0.6 · 800 = 880 correct → 880 / 1120.
  for (const ReviewCurve* c : {&doubt, &seq}) {
    const ReviewCurvePoint& p = c->points[0];
    EXPECT_EQ(p.handFrames, 1);
    EXPECT_DOUBLE_EQ(p.accuracyAtTarget, 880.0 / 1120.0);
    EXPECT_DOUBLE_EQ(p.autoAccuracyAtTarget, 560.0 / 840.0);
    EXPECT_DOUBLE_EQ(p.atThreshold.accuracy(), 0.75);
    EXPECT_DOUBLE_EQ(p.atThreshold.completeness(), 1.0);
  }
  EXPECT_EQ(doubt.points[0].added, 2);
  EXPECT_EQ(seq.points[0].added, -1);

  // Doubt, step 2: the grid is sure everywhere, so the farthest frame from
  // the hand frame wins (0: 2 frames away). Then the right cells are 0.5
  // (one safe, one unsafe): frames 1 and 3 are half unsure, equally far, and
  // the earlier one comes first.
  EXPECT_EQ(doubt.points[1].added, 0);
  EXPECT_EQ(doubt.points[2].added, 1);
  EXPECT_EQ(doubt.points[3].added, 3);
  // Step 2 (hand 0 and 2; sequential 1 and 3 is its mirror): the right cells
  // are labelled safe at confidence 0.5, right for frame 3, wrong for frame 1.
  // All frames: (800, 800) hand, (1200, 1200) sure, (1600, 1400) at 0.5.
  for (const ReviewCurve* c : {&doubt, &seq}) {
    const ReviewCurvePoint& p = c->points[1];
    EXPECT_DOUBLE_EQ(p.accuracyAt[0], 1.0);
    EXPECT_DOUBLE_EQ(p.accuracyAt[1], 1240.0 / 1280.0);
    EXPECT_DOUBLE_EQ(p.atThreshold.completeness(), 0.75);  // 0.5 cells are unsure at T = 0.9
    EXPECT_DOUBLE_EQ(p.atThreshold.accuracy(), 1.0);
  }
  EXPECT_EQ(doubt.handFramesToTarget, 2);
  EXPECT_EQ(seq.handFramesToTarget, 2);
  EXPECT_DOUBLE_EQ(r.doubtOverSequential().value(), 1.0);
  // Reach levels: 97 % at 2 frames (100 % then); 100 % also at 2 for both.
  EXPECT_EQ(doubt.handFramesToReach, (std::vector<std::optional<int>>{2, 2, 2, 2, 2}));
  // Every frame painted: the drive is its hand masks.
  EXPECT_DOUBLE_EQ(doubt.points[3].accuracyAt[1], 1.0);
  EXPECT_TRUE(std::isnan(doubt.points[3].autoAccuracyAtTarget));

  const nlohmann::json j = r.toJson();
  EXPECT_EQ(j["curves"][0]["order"], "doubt");
  EXPECT_EQ(j["curves"][0]["points"][1]["added"], 0);
  EXPECT_TRUE(j["curves"][1]["points"][0]["added"].is_null());
  EXPECT_EQ(j["curves"][1]["hand_frames_to_target"], 2);
  EXPECT_TRUE(j["curves"][0]["points"][3]["auto_accuracy_at_target"].is_null());
  EXPECT_EQ(j["curves"][0]["hand_frames_to_reach"][4]["accuracy"], 0.999);
  EXPECT_EQ(j["curves"][0]["hand_frames_to_reach"][4]["hand_frames"], 2);
}

TEST(ReviewCurve, ExpectedErrorRanksByHowWrongTheAnnotatorExpectsToBe) {
  test::TempDir dir;
  writeHalvesDrive(dir / "d");
  const Simulation sim(dir / "d");
  ReviewCurveOptions o = gridOptions();
  o.orders = {ReviewOrderKind::Doubt};
  o.regionDoubt = RegionDoubt::ExpectedError;
  o.doubt.distanceWeight = 0;  // the region doubt alone (ties in frame order)
  const ReviewCurves r = sim.run(o);
  EXPECT_EQ(r.regionDoubt, "expected-error");
  // After frame 2 the grid is sure (P = 1): no doubt anywhere, frame 0 first.
  // After 0 and 2 the right cells are P = 0.5 (expected error 0.5 on half the
  // frame) for both remaining frames: frame 1 first.
  std::vector<int> added;
  for (const ReviewCurvePoint& p : r.curves[0].points) added.push_back(p.added);
  EXPECT_EQ(added, (std::vector<int>{2, 0, 1, 3}));
  EXPECT_EQ(parseRegionDoubt("unsure"), RegionDoubt::UnsureShare);
  EXPECT_THROW(parseRegionDoubt("maybe"), std::invalid_argument);
}

TEST(ReviewCurve, TheRepresentativeFirstFrameIsTheAppearanceMedoidOfThePool) {
  test::TempDir dir;
  writeHalvesDrive(dir / "d");
  // Frames 0–2 black with a white left share of 0, 0.5 and 1; frame 3 blue.
  // L1 sums: 1 + 2 + 2, 1 + 1 + 2, 2 + 1 + 2, 6: frame 1 (the middle is 2).
  const double white[] = {0, 0.5, 1};
  for (int f = 0; f < 4; ++f) {
    cv::Mat img(20, 20, CV_8UC3, f == 3 ? cv::Scalar(255, 0, 0) : cv::Scalar(0, 0, 0));
    if (f < 3) img.colRange(0, static_cast<int>(white[f] * 20)).setTo(cv::Scalar(255, 255, 255));
    cv::imwrite((dir / "d" / "frames" / (std::string(5, '0') + std::to_string(f) + ".png")).string(), img);
  }
  const Simulation sim(dir / "d");
  ReviewCurveOptions o = gridOptions();
  o.orders = {ReviewOrderKind::Doubt, ReviewOrderKind::Sequential};
  o.maxHandFrames = 1;
  o.firstFrame = FirstFrame::Representative;
  const ReviewCurves r = sim.run(o);
  EXPECT_EQ(r.firstFrame, "representative");
  EXPECT_EQ(r.curves[0].points[0].added, 1);
  EXPECT_EQ(r.curves[1].points[0].added, -1);  // Sequential keeps the middle frame
  // Frame 1's grid is right on frames 0 and 1 and wrong on the right halves of 2 and 3:
  // 400 hand px, then 800 of 1,200 auto px correct, as frame 2 gives by symmetry.
  EXPECT_DOUBLE_EQ(r.curves[0].points[0].accuracyAtTarget, 880.0 / 1120.0);
  EXPECT_EQ(r.toJson()["first_frame"], "representative");
  o.firstFrame = FirstFrame::Middle;
  EXPECT_EQ(sim.run(o).curves[0].points[0].added, 2);
  EXPECT_EQ(parseFirstFrame("middle"), FirstFrame::Middle);
  EXPECT_THROW(parseFirstFrame("best"), std::invalid_argument);
}

TEST(ReviewCurve, ThePoolIsEveryKthFrameAndEveryFrameIsScored) {
  test::TempDir dir;
  writeHalvesDrive(dir / "d");
  const Simulation sim(dir / "d");
  ReviewCurveOptions o = gridOptions();
  o.every = 2;  // frames 0 and 2 may be painted
  o.orders = {ReviewOrderKind::Doubt};
  const ReviewCurves r = sim.run(o);
  EXPECT_EQ(r.frames, 4u);
  EXPECT_EQ(r.pool, 2u);
  ASSERT_EQ(r.curves[0].points.size(), 2u);  // at most the pool
  EXPECT_EQ(r.curves[0].points[0].added, 2);
  EXPECT_EQ(r.curves[0].points[1].added, 0);
}

TEST(ReviewCurve, TheClassifierWaitsForBothLabelsAndIsExactWhenAllIsPainted) {
  test::TempDir dir;
  writeHalvesDrive(dir / "d", {40, 40});
  const Simulation sim(dir / "d");
  ReviewCurveOptions o = gridOptions();
  o.annotator = Annotator::Classifier;
  o.orders = {ReviewOrderKind::Doubt, ReviewOrderKind::Sequential, ReviewOrderKind::Random};
  o.appearance.block = 5;
  o.appearance.forest.trees = 4;
  o.appearance.forest.maxDepth = 6;
  const ReviewCurves r = sim.run(o);
  ASSERT_EQ(r.curves.size(), 3u);
  // Both start on frame 2, all safe: no classifier can be trained from one
  // label, so the drive is the hand frame alone (a quarter of its pixels) …
  for (int order : {0, 1}) {
    const ReviewCurvePoint& first = r.curves[static_cast<std::size_t>(order)].points[0];
    EXPECT_TRUE(std::isnan(first.accuracyAtTarget));
    EXPECT_DOUBLE_EQ(first.atThreshold.completeness(), 0.25);
    EXPECT_DOUBLE_EQ(first.atThreshold.accuracy(), 1.0);
  }
  // … and every other frame is fully doubtful: the farthest comes next.
  EXPECT_EQ(r.curves[0].points[1].added, 0);
  EXPECT_GT(r.curves[0].points[1].atThreshold.completeness(), 0.5);
  for (const ReviewCurve& c : r.curves) {
    ASSERT_EQ(c.points.size(), 4u);
    EXPECT_DOUBLE_EQ(c.points[3].accuracyAt[1], 1.0) << reviewOrderKindName(c.order);
    EXPECT_DOUBLE_EQ(c.points[3].atThreshold.completeness(), 1.0);
  }
  // The random order paints each frame once.
  std::vector<int> added;
  for (const ReviewCurvePoint& p : r.curves[2].points) added.push_back(p.added);
  std::sort(added.begin(), added.end());
  EXPECT_EQ(added, (std::vector<int>{0, 1, 2, 3}));
}

TEST(ReviewCurve, TheClassifierScoresALongDriveInChunksWithTheFiguresOfOneCall) {
  // 70 frames: more than one chunk of scored frames. Left half safe, right unsafe.
  test::TempDir dir;
  const std::filesystem::path d = dir / "d";
  test::writeImageDrive(d, 0, 70, {40, 40});
  std::string dots = "frame,dot_x,dot_y\n";
  for (int f = 0; f < 70; ++f) {
    cv::Mat mask(40, 40, CV_8UC1, cv::Scalar(kSafe));
    mask(cv::Rect(20, 0, 20, 40)).setTo(kUnsafe);
    AnnotationStore(d / "annotations").writeMask(f, mask);
    dots += std::to_string(f) + ",19.5,19.5\n";
  }
  test::writeText(d / "annotations" / "movement.csv", dots);
  const Simulation sim(d);
  ReviewCurveOptions o = gridOptions();
  o.annotator = Annotator::Classifier;
  o.orders = {ReviewOrderKind::Sequential};
  o.maxHandFrames = 2;
  o.completenessLevels = {0.5, 0.9};
  o.appearance.block = 5;
  o.appearance.forest.trees = 4;
  o.appearance.forest.maxDepth = 6;
  const ReviewCurves r = sim.run(o);
  ASSERT_EQ(r.curves[0].points.size(), 2u);
  // The same step in one call: hand frames 17 and 52 (the middles of two halves of 70).
  const std::vector<std::size_t> hand{17, 52};
  const AppearanceModel model = trainSweepDrawModel(*sim.data, sim.train, hand, o.appearance, 0, sim.sweep.classes);
  const AppearanceScores all = scoreAppearanceBlocks(model, *sim.data, sim.test, heldOutTestFrames(*sim.data, hand), sim.sweep.roi);
  const AccuracyCurve whole = all.curve(Annotator::Classifier);
  const double handPixels = 2 * 40 * 40;
  AccuracyCurve withHand;
  withHand.gold = whole.gold + handPixels;
  withHand.points.push_back({2, handPixels, handPixels});
  for (const CurvePoint& p : whole.points) withHand.points.push_back({p.threshold, p.classified + handPixels, p.correct + handPixels});
  const ReviewCurvePoint& p = r.curves[0].points[1];
  EXPECT_EQ(p.accuracyAt[0], withHand.accuracyAt(0.5));
  EXPECT_EQ(p.accuracyAt[1], withHand.accuracyAt(0.9));
  EXPECT_EQ(p.autoAccuracyAtTarget, whole.accuracyAt(0.7));
  const SweepTally t = all.tally(Annotator::Classifier, ThresholdRule(0.9));
  EXPECT_EQ(p.atThreshold.classified, t.classified + handPixels);
  EXPECT_EQ(p.atThreshold.correct, t.correct + handPixels);
}

TEST(ReviewCurve, RefusesWhatItCannotSimulate) {
  test::TempDir dir;
  writeHalvesDrive(dir / "d");
  const Simulation sim(dir / "d");
  ReviewCurveOptions o = gridOptions();
  o.every = 5;  // only frame 0 is a multiple of 5: a pool of one, one step
  EXPECT_EQ(sim.run(o).curves[0].points.size(), 1u);
  o.every = 0;
  EXPECT_THROW(sim.run(o), std::invalid_argument);
  o = gridOptions();
  o.maxHandFrames = 0;
  EXPECT_THROW(sim.run(o), std::invalid_argument);
  o = gridOptions();
  std::vector<SweepTrainDrive> two = sim.train;
  two.push_back(sim.train[0]);
  EXPECT_THROW(runReviewCurves(*sim.data, two, sim.test, sim.sweep, o), std::invalid_argument);
  EXPECT_THROW(parseReviewOrderKind("backwards"), std::invalid_argument);
  EXPECT_EQ(parseReviewOrderKind("random"), ReviewOrderKind::Random);
}

TEST(CliReviewCurve, PrintsTheCurvesAndPlotsThem) {
  test::TempDir dir;
  writeHalvesDrive(dir / "d");
  const std::string cli = DIGIHEAD_CLI;
  const std::string d = (dir / "d").string(), plot = (dir / "curve.png").string();
  const test::CommandResult r = test::runCommand(cli + " review-curve " + d +
                                                 " --annotator grid --grid-mode single --classes annotations --roi-top 0"
                                                 " --max-hand 3 --order sequential,doubt --json --plot " + plot);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["annotator"], "grid");
  EXPECT_EQ(j["frames"], 4);
  ASSERT_EQ(j["curves"].size(), 2u);
  EXPECT_EQ(j["curves"][0]["order"], "sequential");
  EXPECT_EQ(j["curves"][0]["points"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["curves"][0]["points"][0]["accuracy_at_target"].get<double>(), 880.0 / 1120.0);
  EXPECT_EQ(j["doubt_over_sequential"], 1.0);
  const cv::Mat png = cv::imread(plot);
  EXPECT_EQ(png.cols, 640);
  EXPECT_EQ(png.rows, 400);

  const test::CommandResult inside = test::runCommand(cli + " review-curve " + d + " --annotator grid --plot " +
                                                      (dir / "d" / "annotations" / "curve.png").string());
  EXPECT_EQ(inside.exitCode, 1);
  EXPECT_NE(inside.err.find("annotations"), std::string::npos) << inside.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "d" / "annotations" / "curve.png"));
  const test::CommandResult bad = test::runCommand(cli + " review-curve " + d + " --order backwards");
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.err.find("unknown review order 'backwards'"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace digihead
