#include <gtest/gtest.h>

#include <QAction>
#include <QElapsedTimer>
#include <QTimer>
#include <QUndoStack>
#include <iostream>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "actions/workbench_actions.h"
#include "actions/workbench_settings.h"
#include "drive/annotation_store.h"
#include "jobs/job_runner.h"
#include "main_window.h"
#include "panes/crayon_pane.h"
#include "session/appearance_assistant.h"
#include "session/review_queue.h"
#include "test_support.h"
#include "views/crayon_canvas.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

constexpr int kW = 320, kH = 240, kBoundary = 160;

// Frames whose left half is asphalt-like (grey, fine noise) and right half
// grass-like (green, coarse blotches): the textures, not the position, tell them apart
// once the classifier has seen painted examples of each.
void writeTwoTextureDrive(const std::filesystem::path& dir, int count) {
  std::filesystem::create_directories(dir / "frames");
  Drive d = Drive::create(dir, "two textures", 30);
  d.setFramesPattern("frames/%06d.png");
  d.save();
  std::mt19937 rng(7);
  std::normal_distribution<double> fine(0, 14), coarse(0, 40);
  for (int f = 0; f < count; ++f) {
    cv::Mat img(kH, kW, CV_8UC3);
    cv::Mat blotch(kH / 8 + 1, kW / 8 + 1, CV_64F);
    for (int y = 0; y < blotch.rows; ++y)
      for (int x = 0; x < blotch.cols; ++x) blotch.at<double>(y, x) = coarse(rng);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (x < kBoundary) {
          const int g = cv::saturate_cast<uchar>(105 + fine(rng));
          img.at<cv::Vec3b>(y, x) = {static_cast<uchar>(g), static_cast<uchar>(g), static_cast<uchar>(g)};
        } else {
          const double b = blotch.at<double>(y / 8, x / 8) + fine(rng) / 2;
          img.at<cv::Vec3b>(y, x) = {cv::saturate_cast<uchar>(50 + b / 2), cv::saturate_cast<uchar>(140 + b),
                                     cv::saturate_cast<uchar>(60 + b / 2)};
        }
      }
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    cv::imwrite((dir / "frames" / name).string(), img);
  }
}

using Fixture = digihead::test::WorkbenchFixture;

// Share of the unpainted pixels of a side that the prediction labels `label`.
double shareOf(const cv::Mat& prediction, const cv::Mat& painted, bool left, int label) {
  int n = 0, hit = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = left ? 0 : kBoundary + 10; x < (left ? kBoundary - 10 : kW); ++x) {
      if (painted.at<uchar>(y, x) != kUnannotated) continue;
      ++n;
      hit += prediction.at<uchar>(y, x) == label;
    }
  return n ? static_cast<double>(hit) / n : 0;
}

}  // namespace

TEST(AppearanceAssist, PaintedStrokesRetrainTheClassifierAndItsPredictionCanBeAccepted) {
  Fixture f;
  writeTwoTextureDrive(f.drive, 4);
  MainWindow w(&f.settings);
  w.resize(1100, 800);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  w.jobs()->waitForAll();
  w.showPane(MainWindow::kRegionsPane);
  AppearanceAssistant* assist = w.appearanceAssistant();
  assist->setRetrainDelay(30);
  w.actions()->classifierAssist->setChecked(true);
  CrayonCanvas* canvas = w.crayonPane()->canvas();
  auto at = [&](double x, double y) { return canvas->imageTransform().map(QPointF(x, y)).toPoint(); };
  auto stroke = [&](RegionLabel label, QPointF a, QPointF b) {
    canvas->setLabel(label);
    QTest::mousePress(canvas, Qt::LeftButton, {}, at(a.x(), a.y()));
    QTest::mouseMove(canvas, at(b.x(), b.y()));
    QTest::mouseRelease(canvas, Qt::LeftButton, {}, at(b.x(), b.y()));
  };
  canvas->setBrushSize(14);
  // A few strokes on each texture, as an annotator would.
  stroke(kSafe, {30, 200}, {120, 200});
  stroke(kSafe, {40, 40}, {40, 180});
  stroke(kUnsafe, {200, 200}, {290, 200});
  stroke(kUnsafe, {280, 40}, {280, 180});
  const cv::Mat painted = canvas->mask().clone();
  ASSERT_GT(cv::countNonZero(painted == kSafe), 1000);
  ASSERT_GT(cv::countNonZero(painted == kUnsafe), 1000);

  // The GUI stays live while it trains: the longest gap between event-loop turns is printed.
  QElapsedTimer clock;
  clock.start();
  qint64 last = clock.nsecsElapsed(), longest = 0;
  QTimer beat;
  beat.setInterval(0);
  QObject::connect(&beat, &QTimer::timeout, [&] {
    const qint64 now = clock.nsecsElapsed();
    longest = std::max(longest, now - last);
    last = now;
  });
  beat.start();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !canvas->prediction().empty(); }, 20000));
  beat.stop();
  const double untilShownMs = static_cast<double>(clock.nsecsElapsed()) / 1e6;
  EXPECT_EQ(assist->trainCount(), 1);
  std::cout << "[ measure  ] classifier assist: prediction shown " << untilShownMs << " ms after the last stroke (train "
            << assist->lastTrainSeconds() * 1000 << " ms on " << assist->lastStats().safeKept << " safe / "
            << assist->lastStats().unsafeKept << " unsafe samples); longest event-loop stall " << longest / 1e6 << " ms\n";

  // Trained on the painted strokes only, it labels most of the rest of each
  // texture, never wrongly (at T = 0.9 the doubtful blocks stay unsure).
  const cv::Mat prediction = canvas->prediction().clone();
  EXPECT_GT(shareOf(prediction, painted, true, kSafe), 0.7);
  EXPECT_GT(shareOf(prediction, painted, false, kUnsafe), 0.7);
  EXPECT_LT(shareOf(prediction, painted, true, kUnsafe), 0.01);
  EXPECT_LT(shareOf(prediction, painted, false, kSafe), 0.01);
  // A proposal is not the annotation: the mask is still exactly what was painted.
  EXPECT_EQ(cv::countNonZero(canvas->mask() != painted), 0);
  // It is drawn: an unpainted asphalt pixel turns bluer than the bare frame.
  const QPoint probe = at(60, 60);
  const QImage with = canvas->grab().toImage();
  w.actions()->hideOverlay->trigger();
  const QImage bare = canvas->grab().toImage();
  w.actions()->hideOverlay->trigger();
  EXPECT_GT(qBlue(with.pixel(probe)) - qRed(with.pixel(probe)), qBlue(bare.pixel(probe)) - qRed(bare.pixel(probe)) + 20);

  // Accepting fills the unpainted pixels with the prediction, painted ones stay; one undo step.
  const int undoBefore = canvas->undoStack()->count();
  w.actions()->acceptPrediction->trigger();
  EXPECT_EQ(canvas->undoStack()->count(), undoBefore + 1);
  cv::Mat expected = painted.clone();
  prediction.copyTo(expected, painted == kUnannotated);
  EXPECT_EQ(cv::countNonZero(canvas->mask() != expected), 0);
  EXPECT_TRUE(digihead::test::onlyLabels(canvas->mask()));
  canvas->undoStack()->undo();
  EXPECT_EQ(cv::countNonZero(canvas->mask() != painted), 0);

  // A correction stroke retrains.
  stroke(kSafe, {80, 30}, {130, 110});
  ASSERT_TRUE(QTest::qWaitFor([&] { return assist->trainCount() == 2; }, 20000)) << assist->trainCount();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !assist->busy(); }, 20000));

  // The next frame is predicted by the model trained so far, without retraining;
  // the frame just left was saved and is a training frame from now on.
  w.showFrame(1);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_TRUE(canvas->prediction().empty());  // a frame's proposal never shows on another frame
  ASSERT_TRUE(QTest::qWaitFor([&] { return !canvas->prediction().empty(); }, 20000));
  EXPECT_EQ(assist->trainCount(), 2);
  const cv::Mat none = cv::Mat::zeros(kH, kW, CV_8UC1);
  EXPECT_GT(shareOf(canvas->prediction(), none, true, kSafe), 0.7);
  EXPECT_GT(shareOf(canvas->prediction(), none, false, kUnsafe), 0.7);
  EXPECT_LT(shareOf(canvas->prediction(), none, true, kUnsafe), 0.01);
  EXPECT_LT(shareOf(canvas->prediction(), none, false, kSafe), 0.01);

  // Switched off, the proposal goes away.
  w.actions()->classifierAssist->setChecked(false);
  EXPECT_TRUE(canvas->prediction().empty());
}

TEST(AppearanceAssist, OneLabelAloneTrainsNothingAndSaysWhy) {
  Fixture f;
  writeTwoTextureDrive(f.drive, 2);
  MainWindow w(&f.settings);
  w.resize(900, 700);
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  w.jobs()->waitForAll();
  w.showPane(MainWindow::kRegionsPane);
  AppearanceAssistant* assist = w.appearanceAssistant();
  assist->setRetrainDelay(10);
  QString status;
  QObject::connect(assist, &AppearanceAssistant::statusChanged, [&](const QString& s) { status = s; });
  w.actions()->classifierAssist->setChecked(true);
  CrayonCanvas* canvas = w.crayonPane()->canvas();
  canvas->setLabel(kSafe);
  const QPoint a = canvas->imageTransform().map(QPointF(30, 200)).toPoint();
  const QPoint b = canvas->imageTransform().map(QPointF(120, 200)).toPoint();
  QTest::mousePress(canvas, Qt::LeftButton, {}, a);
  QTest::mouseMove(canvas, b);
  QTest::mouseRelease(canvas, Qt::LeftButton, {}, b);
  ASSERT_TRUE(QTest::qWaitFor([&] { return status.contains("both safe and unsafe"); }, 20000));
  ASSERT_TRUE(QTest::qWaitFor([&] { return !assist->busy(); }, 20000));
  EXPECT_FALSE(assist->hasModel());
  EXPECT_TRUE(canvas->prediction().empty());
}

TEST(AppearanceAssist, AfterAClassifierRunACorrectionRetrainsOnTheHandMasksAndReannotatesTheDrive) {
  Fixture f;
  writeTwoTextureDrive(f.drive, 6);
  // Frame 1 painted as it looks: the grey half safe, the green half unsafe; every frame Center.
  cv::Mat painted(kH, kW, CV_8UC1, cv::Scalar(kSafe));
  painted.colRange(kBoundary, kW).setTo(kUnsafe);
  const AnnotationStore store(f.drive / "annotations");
  store.writeMask(1, painted);
  MovementDots dots;
  for (int frame = 0; frame < 6; ++frame) dots.set({frame, kW / 2.0, kH / 2.0, {}});
  store.writeMovement(dots);
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  w.jobs()->waitForAll();
  w.reviewQueue()->setRelearnDelay(50);
  AppearanceAssistant* assist = w.appearanceAssistant();
  // A first model from the hand masks (Assist stays off), then the drive annotated with it.
  ASSERT_GT(assist->relearnFromDrive(), 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return assist->hasModel(); }, 30000));
  ASSERT_EQ(assist->lastStats().frames, 1);
  ASSERT_GT(w.annotateDrive(Annotator::Classifier), 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.reviewQueue()->running(); }, 30000));
  const cv::Point grey(20, kH / 2), green(kW - 20, kH / 2);
  ASSERT_EQ(w.reviewQueue()->autoMask(4).at<uchar>(grey), kSafe);
  ASSERT_EQ(w.reviewQueue()->autoMask(4).at<uchar>(green), kUnsafe);

  // The annotator corrects frame 3: the green is safe there. Saved, it retrains on frames 1 and 3 in the
  // background (green now safe in one, unsafe in the other: no longer sure) and re-annotates the drive.
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(3);
  ASSERT_TRUE(w.waitForFrame());
  ASSERT_TRUE(w.crayonPane()->startFrom(cv::Mat(kH, kW, CV_8UC1, cv::Scalar(kSafe)), "correct"));
  ASSERT_TRUE(w.crayonPane()->save());
  ASSERT_TRUE(QTest::qWaitFor(
      [&] {
        return assist->trainCount() == 2 && !w.reviewQueue()->relearnPending() && !w.reviewQueue()->running() &&
               w.reviewQueue()->autoMask(4).at<uchar>(green) != kUnsafe;
      },
      30000));
  EXPECT_EQ(assist->lastStats().frames, 2);
  EXPECT_EQ(w.reviewQueue()->autoMask(4).at<uchar>(grey), kSafe);
  // The hand masks are as painted.
  EXPECT_EQ(cv::countNonZero(store.readMask(1) != painted), 0);
  EXPECT_EQ(cv::countNonZero(store.readMask(3) != kSafe), 0);
}
