#include "annotate/frame_annotator.h"

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "annotate/drive_annotation.h"
#include "appearance/appearance_annotation.h"
#include "appearance/appearance_training.h"
#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

// A model that tells a frame's dark left half (safe) from its bright right half.
AppearanceModel halvesModel(cv::Size size) {
  cv::Mat bgr(size, CV_8UC3), mask(size, CV_8UC1, cv::Scalar(kUnannotated));
  cv::randu(bgr, 0, 60);
  cv::Mat right = bgr(cv::Rect(size.width / 2, 0, size.width / 2, size.height));
  right += cv::Scalar(180, 180, 180);
  mask(cv::Rect(0, 0, size.width / 4, size.height)).setTo(kSafe);
  mask(cv::Rect(3 * size.width / 4, 0, size.width / 4, size.height)).setTo(kUnsafe);
  AppearanceOptions o;
  o.block = 5;
  o.usePrior = false;
  o.forest.trees = 4;
  o.forest.maxDepth = 6;
  return trainAppearance({{bgr, mask, 0}}, o);
}

TEST(FrameAnnotator, NamesOfTheThreeAnnotators) {
  for (Annotator a : {Annotator::Grid, Annotator::Classifier, Annotator::Combined}) EXPECT_EQ(annotatorFromName(annotatorName(a)), a);
  try {
    annotatorFromName("forest");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "unknown annotator 'forest' (grid, classifier, combined)");
  }
}

TEST(FrameAnnotator, TheGridsGiveOneMaskPerClassWithoutPixels) {
  PGridSet set;
  cv::Mat safeBelow(8, 16, CV_8UC1, cv::Scalar(kUnsafe));
  safeBelow(cv::Rect(0, 4, 16, 4)).setTo(kSafe);
  set.add(0, safeBelow);
  const auto grids = makeGridAnnotator(set, {2, 0.9, {}});
  EXPECT_EQ(grids->kind(), Annotator::Grid);
  EXPECT_FALSE(grids->readsPixels());
  EXPECT_NO_THROW(grids->checkFrameSize({16, 8}));
  const FrameAnnotation a = grids->annotate({}, 0, true);
  EXPECT_EQ(cv::countNonZero(a.mask != safeBelow), 0);
  EXPECT_EQ(a.confidence.at<unsigned char>(7, 0), 255);
  EXPECT_EQ(a.confidence.at<unsigned char>(0, 0), 0);
  EXPECT_TRUE(grids->annotate({}, 0, false).confidence.empty());
  EXPECT_THROW(makeGridAnnotator(PGridSet{}, {}), std::invalid_argument);
  EXPECT_THROW(makeGridAnnotator(set, {0, 0.9, {}}), std::invalid_argument);
}

// The one drive loop with the appearance model: each mask is exactly
// annotateFrame()'s for its frame, and --range now works for the model too.
TEST(FrameAnnotator, TheClassifierAnnotatesADriveFrameByFrameInARange) {
  test::TempDir dir;
  test::writeImageDrive(dir / "d", 0, 6, {40, 20});
  const AppearanceModel model = halvesModel({40, 20});
  const auto classifier = makeAppearanceAnnotator(model, Annotator::Classifier, 0.9);
  EXPECT_TRUE(classifier->readsPixels());
  DriveAnnotationOptions o;
  o.range = {2, 5};
  o.confidence = true;
  o.overlay = true;
  const Drive drive = Drive::open(dir / "d");
  const DriveAnnotationResult r = annotateDrive(drive, *classifier, {{2, 0.0}, {3, 30.0}}, dir / "out", o);
  EXPECT_EQ(r.frames, 3u);
  EXPECT_EQ(r.framesWithoutClass, 1u);  // frame 4
  EXPECT_EQ(r.framesUnreadable, 0u);
  const AnnotationStore out(dir / "out");
  EXPECT_EQ(out.maskFrames(), (std::vector<int>{2, 3, 4}));
  const MovementClass right = model.classifier().classify(30.0, 40);
  const cv::Mat expected = annotateFrame(model, drive.openFrames()->read(3, FrameMode::Color), right, ThresholdRule(0.9)).mask;
  EXPECT_EQ(cv::countNonZero(out.readMask(3) != expected), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "confidence" / "000004.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "overlay" / "000004.jpg"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "overlay" / "000005.jpg"));
}

// An unreadable frame: the model has nothing to annotate from, so it gets no
// mask and is counted; the grids still write the frame's mask (they need no pixels).
TEST(FrameAnnotator, AnUnreadableFrameIsSkippedByTheModelNotByTheGrids) {
  test::TempDir dir;
  test::writeImageDrive(dir / "d", 0, 4, {40, 20});
  test::writeText(dir / "d" / "frames" / "000001.png", "garbage");
  const Drive drive = Drive::open(dir / "d");
  UnreadableFrames unreadable(UnreadableFramePolicy::Skip);
  DriveAnnotationOptions o;
  o.unreadable = &unreadable;
  const DriveAnnotationResult r =
      annotateDrive(drive, *makeAppearanceAnnotator(halvesModel({40, 20}), Annotator::Classifier, 0.9), {}, dir / "model", o);
  EXPECT_EQ(r.framesUnreadable, 1u);
  EXPECT_EQ(unreadable.count(), 1u);
  EXPECT_EQ(AnnotationStore(dir / "model").maskFrames(), (std::vector<int>{0, 2, 3}));

  PGridSet set;
  set.add(0, cv::Mat(20, 40, CV_8UC1, cv::Scalar(kSafe)));
  UnreadableFrames again(UnreadableFramePolicy::Skip);
  o.unreadable = &again;
  o.overlay = true;  // the only reason the grids decode a frame
  const DriveAnnotationResult g = annotateDrive(drive, *makeGridAnnotator(set, {5, 0.9, {}}), {}, dir / "grids", o);
  EXPECT_EQ(g.framesUnreadable, 1u);
  EXPECT_EQ(AnnotationStore(dir / "grids").maskFrames(), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_FALSE(std::filesystem::exists(dir / "grids" / "overlay" / "000001.jpg"));
  // Without a policy the first unreadable frame is an error.
  o.unreadable = nullptr;
  EXPECT_THROW(annotateDrive(drive, *makeAppearanceAnnotator(halvesModel({40, 20}), Annotator::Classifier, 0.9), {}, dir / "strict", o),
               InputError);
}

TEST(FrameAnnotator, AModelOfAnotherFrameSizeIsRefusedNamingBoth) {
  cv::Mat bgr(20, 40, CV_8UC3, cv::Scalar(10, 10, 10)), mask(20, 40, CV_8UC1, cv::Scalar(kSafe));
  bgr(cv::Rect(20, 0, 20, 20)).setTo(cv::Scalar(200, 200, 200));
  mask(cv::Rect(20, 0, 20, 20)).setTo(kUnsafe);
  AppearanceOptions o;
  o.block = 5;
  o.forest.trees = 2;
  const AppearanceModel withPrior = trainAppearance({{bgr, mask, 0}}, o);  // a prior ties it to 40×20
  ASSERT_TRUE(withPrior.hasPrior());
  const auto a = makeAppearanceAnnotator(withPrior, Annotator::Combined, 0.9);
  try {
    a->checkFrameSize({80, 40});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "the model was trained on 40x20 frames but the drive's are 80x40");
  }
  EXPECT_THROW(makeAppearanceAnnotator(withPrior, Annotator::Grid, 0.9), std::invalid_argument);
}

}  // namespace
}  // namespace digihead
