#include <gtest/gtest.h>

#include <set>

#include <QAction>
#include <QFileInfo>
#include <QLabel>
#include <QStatusBar>
#include <QTabWidget>
#include <QUndoStack>

#include "drive/annotation_store.h"
#include "jobs/job_runner.h"
#include "panes/crayon_pane.h"
#include "panes/evaluate_pane.h"
#include "panes/grids_pane.h"
#include <opencv2/imgcodecs.hpp>

#include "../core/movement/movement_test_images.h"
#include "actions/workbench_actions.h"
#include "actions/workbench_settings.h"
#include "jobs/frame_loader.h"
#include "jobs/suggestion_loader.h"
#include "main_window.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/detection_file.h"
#include "movement/drive_movement_detection.h"
#include "panes/movement_pane.h"
#include "session/mask_propagation_run.h"
#include "test_support.h"
#include "views/movement_frame_view.h"
#include "views/timeline_widget.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::shiftEstimate;
using digihead::test::qpath;

namespace {

constexpr int kW = 64, kH = 48;

using Fixture = digihead::test::WorkbenchFixture;

// `count` 320×240 PNG frames of a textured canvas panning 4 px a frame, lag 2.
void writePanDrive(const std::filesystem::path& dir, int count) {
  std::filesystem::create_directories(dir / "frames");
  Drive d = Drive::create(dir, "pan", 30);
  d.setFramesPattern("frames/%06d.png");
  d.setMovementLag(2);
  d.save();
  const cv::Size size(320, 240);
  const cv::Mat canvas = digihead::test::texturedCanvas({size.width + 4 * count + 20, size.height + 10}, 31);
  for (int f = 0; f < count; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    cv::imwrite((dir / "frames" / name).string(), digihead::test::window(canvas, 4 * count + 10 - 4 * f, size));
  }
}

}  // namespace

TEST(WorkbenchGuidance, OneOfAThingIsSingular) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 150, cv::Size(kW, kH));
  AnnotationStore store(f.drive / "annotations");
  MovementDots dots;
  dots.set({20, 31.5, 20, {}});
  store.writeMovement(dots);
  store.writeMask(100, cv::Mat::ones(kH, kW, CV_8UC1));
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  // Due without a detection: dots on frame 100, regions on frame 0.
  EXPECT_EQ(w.guidanceText().toStdString(), "Due: 1 dot, 1 region (detect movement for the turns)");
  auto* info = w.movementPane()->findChild<QLabel*>("movementInfo");
  ASSERT_NE(info, nullptr);
  EXPECT_TRUE(info->text().endsWith("·  1 frame annotated")) << info->text().toStdString();
  w.showFrame(100);
  ASSERT_TRUE(w.waitForFrame());
  w.movementPane()->placeDot({35.5, 20});
  EXPECT_TRUE(info->text().endsWith("·  2 frames annotated")) << info->text().toStdString();
  EXPECT_EQ(w.guidanceText().toStdString(), "Due: 0 dots, 1 region (detect movement for the turns)");
}

TEST(WorkbenchGuidance, NextFrameDueFollowsTheThesisSamplingForDotsAndRegions) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 250, cv::Size(kW, kH));
  AnnotationStore store(f.drive / "annotations");
  MovementDots dots;
  dots.set({0, 31.5, 20, {}});
  store.writeMovement(dots);
  store.writeMask(100, cv::Mat::ones(kH, kW, CV_8UC1));
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  // Without a detection only every 100th frame is due: 0, 100, 200.
  EXPECT_EQ(w.session()->framesDue(false), (std::vector<int>{100, 200}));
  EXPECT_EQ(w.session()->framesDue(true), (std::vector<int>{0, 200}));
  EXPECT_TRUE(w.guidanceText().startsWith("Due: 2 dots, 2 regions"));
  // Turning (a non-Center class) between frames 30 and 60 adds every 10th frame there.
  std::vector<MovementEstimate> det;
  for (int t = 10; t < 250; ++t) det.push_back(shiftEstimate(t, t >= 30 && t <= 60 ? 8.0 : 0.0));
  w.session()->setDetectedMovement(det);
  EXPECT_EQ(w.session()->framesDue(false), (std::vector<int>{30, 40, 50, 60, 100, 200}));
  EXPECT_EQ(w.guidanceText(), "Due: 6 dots, 6 regions");
  // N goes to the next due frame for the pane's kind of annotation.
  QTest::keyClick(&w, Qt::Key_N);
  EXPECT_EQ(w.currentFrame(), 30);
  ASSERT_TRUE(w.waitForFrame());
  w.movementPane()->placeDot({35.5, 20});
  EXPECT_EQ(w.guidanceText(), "Due: 5 dots, 6 regions");
  QTest::keyClick(&w, Qt::Key_N);
  EXPECT_EQ(w.currentFrame(), 40);
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(150);
  QTest::keyClick(&w, Qt::Key_N);
  EXPECT_EQ(w.currentFrame(), 200);
  QTest::keyClick(&w, Qt::Key_N);
  EXPECT_EQ(w.currentFrame(), 0);  // wraps to the first one still due
  // The timeline's class strip and the movement pane's suggestion come from the detection.
  EXPECT_EQ(w.timeline()->detectedClasses().size(), 240u);
  EXPECT_EQ(w.timeline()->detectedClasses().at(45), MovementClassifier().classify(8.0, kW));
  w.showFrame(45);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_TRUE(w.movementPane()->hasSuggestion());
  ASSERT_TRUE(w.session()->shiftOf(45).has_value());
  EXPECT_DOUBLE_EQ(*w.session()->shiftOf(45), 8.0);
  EXPECT_DOUBLE_EQ(*w.session()->shiftOf(30), 4.0);  // the hand dot wins over the detection
}

TEST(WorkbenchGuidance, DetectMovementRunsAsAJobAndCanBeCancelled) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 40, cv::Size(160, 120));
  MainWindow w(&f.settings);
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  w.jobs()->waitForAll();
  const int id = w.session()->detectMovement("klt");
  ASSERT_GT(id, 0);
  EXPECT_EQ(w.jobs()->runningCount(), 1);
  w.jobs()->waitForAll();
  EXPECT_EQ(w.session()->detectedMovement().size(), 40u);  // every present frame gets an estimate (flagged if unusable)
  // Cancel from the Jobs menu (Escape): the job ends as cancelled and the old detection stays.
  QAction* cancel = w.actions()->cancelJobs;
  ASSERT_GT(w.session()->detectMovement("klt"), 0);
  cancel->trigger();
  w.jobs()->waitForAll();
  EXPECT_EQ(w.jobs()->runningCount(), 0);
  EXPECT_EQ(w.session()->detectedMovement().size(), 40u);
  w.showFrame(20);
  EXPECT_TRUE(w.waitForFrame());  // the UI is still live
}

TEST(WorkbenchGuidance, CarriesThePreviousMaskShiftedByTheDetectedMovement) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 30, cv::Size(kW, kH));
  AnnotationStore store(f.drive / "annotations");
  cv::Mat m(kH, kW, CV_8UC1, cv::Scalar(0));
  m.colRange(10, 20).setTo(1);
  m.colRange(60, 64).setTo(2);
  store.writeMask(5, m);
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  std::vector<MovementEstimate> det;
  for (int t = 0; t < 30; ++t) det.push_back(shiftEstimate(t, 20.0));  // 2 px per frame (lag 10)
  w.session()->setDetectedMovement(det);
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(8);
  ASSERT_TRUE(w.waitForFrame());
  QTest::keyClick(&w, Qt::Key_C);
  const cv::Mat& got = w.crayonPane()->canvas()->mask();
  // Frames 6, 7, 8 → 6 px to the right; what slid in on the left is unannotated, the unsafe strip left the frame.
  EXPECT_EQ(digihead::test::countValue(got, 1), 10 * kH);
  EXPECT_EQ(got.at<uchar>(0, 16), 1);
  EXPECT_EQ(got.at<uchar>(0, 25), 1);
  EXPECT_EQ(got.at<uchar>(0, 15), 0);
  EXPECT_EQ(got.at<uchar>(0, 26), 0);
  EXPECT_EQ(digihead::test::countValue(got, 2), 0);
  EXPECT_TRUE(digihead::test::onlyLabels(got));
  w.crayonPane()->undoStack()->undo();  // one undo step
  EXPECT_EQ(cv::countNonZero(w.crayonPane()->canvas()->mask()), 0);
}

TEST(WorkbenchGuidance, PropagatesThePaintedMaskOverTheNextFramesAsHandMasks) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 30, cv::Size(kW, kH));
  std::filesystem::remove(f.drive / "frames" / "000017.png");  // a gap
  AnnotationStore store(f.drive / "annotations");
  const cv::Mat hand(kH, kW, CV_8UC1, cv::Scalar(2));
  store.writeMask(12, hand);
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(5);
  ASSERT_TRUE(w.waitForFrame());
  // Nothing painted yet, then no detection: each says what to do, and nothing runs.
  EXPECT_EQ(w.propagateMask(3), 0);
  EXPECT_EQ(w.statusBar()->currentMessage(),
            "No mask on frame 5 to propagate: paint it first (or copy or carry an earlier one, P / C).");
  cv::Mat painted(kH, kW, CV_8UC1, cv::Scalar(0));
  painted.colRange(10, 20).setTo(1);
  painted.colRange(60, 64).setTo(2);
  ASSERT_TRUE(w.crayonPane()->startFrom(painted, "paint"));  // unsaved, as after strokes
  QTest::keyClick(&w, Qt::Key_P, Qt::ControlModifier | Qt::ShiftModifier);  // says why before asking N
  EXPECT_EQ(w.statusBar()->currentMessage(), "No detected movement to propagate the mask by: detect movement (Ctrl+D) first.");
  EXPECT_EQ(store.maskFrames(), (std::vector<int>{12}));

  std::vector<MovementEstimate> det;
  for (int t = 0; t < 30; ++t) det.push_back(shiftEstimate(t, 25.0));  // 2.5 px per frame (lag 10)
  w.session()->setDetectedMovement(det);
  ASSERT_GT(w.propagateMask(3), 0);
  w.jobs()->waitForAll();
  EXPECT_EQ(w.statusBar()->currentMessage(), "Frames 6–8 got frame 5's mask.");
  EXPECT_EQ(store.maskFrames(), (std::vector<int>{5, 6, 7, 8, 12}));  // the painted source is saved first
  EXPECT_FALSE(w.crayonPane()->hasUnsavedChanges());
  // Σ 2.5, 5, 7.5 px → 3, 5, 8 whole pixels to the right.
  const struct {
    int frame, dx;
  } expected[] = {{6, 3}, {7, 5}, {8, 8}};
  for (const auto& e : expected) {
    const cv::Mat got = store.readMask(e.frame, cv::Size(kW, kH));
    cv::Mat want(kH, kW, CV_8UC1, cv::Scalar(0));
    want.colRange(10 + e.dx, 20 + e.dx).setTo(1);
    want.colRange(std::min(kW, 60 + e.dx), kW).setTo(2);
    EXPECT_EQ(cv::countNonZero(got != want), 0) << "frame " << e.frame;
  }
  EXPECT_EQ(store.readMask(6).at<uchar>(0, 63), 2);
  EXPECT_EQ(digihead::test::countValue(store.readMask(7), 2), 0);

  // From frame 10: frame 11 gets a mask, frame 12's hand mask stops the run and is kept.
  w.showFrame(10);
  ASSERT_TRUE(w.waitForFrame());
  ASSERT_TRUE(w.crayonPane()->startFrom(painted, "paint"));
  ASSERT_GT(w.propagateMask(3), 0);
  w.jobs()->waitForAll();
  EXPECT_EQ(w.statusBar()->currentMessage(),
            "Frame 11 got frame 10's mask; stopped at frame 12, which has a hand mask (kept).");
  EXPECT_EQ(store.maskFrames(), (std::vector<int>{5, 6, 7, 8, 10, 11, 12}));
  EXPECT_EQ(cv::countNonZero(store.readMask(12) != hand), 0);
  // The propagated frame on screen shows its new mask.
  w.showFrame(11);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_EQ(w.crayonPane()->canvas()->mask().at<uchar>(0, 12), 0);  // 10 + round(2.5) = 13 is the first safe column
  EXPECT_EQ(w.crayonPane()->canvas()->mask().at<uchar>(0, 13), 1);

  // A missing frame and the drive's end stop it too.
  for (const auto& [from, message] : {std::pair{15, "Frame 16 got frame 15's mask; stopped before frame 17, missing from the drive."},
                                      std::pair{28, "Frame 29 got frame 28's mask; stopped at the end of the drive (frame 29)."}}) {
    w.showFrame(from);
    ASSERT_TRUE(w.waitForFrame());
    ASSERT_TRUE(w.crayonPane()->startFrom(painted, "paint"));
    ASSERT_GT(w.propagateMask(5), 0);
    w.jobs()->waitForAll();
    EXPECT_EQ(w.statusBar()->currentMessage(), message);
  }
  EXPECT_EQ(store.maskFrames(), (std::vector<int>{5, 6, 7, 8, 10, 11, 12, 15, 16, 28, 29}));
}

TEST(WorkbenchGuidance, ACancelledPropagationKeepsOnlyWholeMasksOfTheFirstFrames) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 600, cv::Size(kW, kH));  // long enough that Esc lands mid-run
  AnnotationStore store(f.drive / "annotations");
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  std::vector<MovementEstimate> det;
  for (int t = 0; t < 600; ++t) det.push_back(shiftEstimate(t, 10.0));  // 1 px per frame
  w.session()->setDetectedMovement(det);
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(2);
  ASSERT_TRUE(w.waitForFrame());
  cv::Mat painted(kH, kW, CV_8UC1, cv::Scalar(0));
  painted.colRange(0, 8).setTo(1);
  ASSERT_TRUE(w.crayonPane()->startFrom(painted, "paint"));
  // Esc once three frames are written, while the run goes on.
  QObject::connect(w.jobs(), &JobRunner::jobProgress, &w, [&w](int, qint64 done, qint64) {
    if (done >= 3) w.actions()->cancelJobs->trigger();
  });
  ASSERT_GT(w.propagateMask(1000), 0);
  EXPECT_EQ(w.propagateMask(5), 0);  // one run at a time
  EXPECT_EQ(w.statusBar()->currentMessage(), "Propagate is already running.");
  ASSERT_TRUE(QTest::qWaitFor([&w] { return w.jobs()->runningCount() == 0; }, 20000));
  const QString message = w.statusBar()->currentMessage();
  EXPECT_TRUE(message.startsWith("Frames 3–")) << message.toStdString();
  EXPECT_TRUE(message.contains("; cancelled")) << message.toStdString();
  // What was written is frames 3, 4, … in a row, each a whole mask.
  const std::vector<int> frames = store.maskFrames();
  ASSERT_GE(frames.size(), 4u);
  EXPECT_EQ(frames.front(), 2);
  EXPECT_LT(frames.size(), 598u);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i], 2 + static_cast<int>(i));
    const cv::Mat got = store.readMask(frames[i], cv::Size(kW, kH));
    EXPECT_EQ(digihead::test::countValue(got, 1), std::max(0, std::min(8, kW - static_cast<int>(i))) * kH) << frames[i];
  }
}

TEST(WorkbenchGuidance, OpeningAnotherDriveEndsAPropagationBeforeItWritesIntoTheOldOne) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 600, cv::Size(kW, kH));  // long enough that the open lands mid-run
  const std::filesystem::path other = f.tmp / "other";
  digihead::test::writeImageDrive(other, 0, 10, cv::Size(kW, kH));
  AnnotationStore store(f.drive / "annotations");
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  std::vector<MovementEstimate> det;
  for (int t = 0; t < 600; ++t) det.push_back(shiftEstimate(t, 10.0));
  w.session()->setDetectedMovement(det);
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(2);
  ASSERT_TRUE(w.waitForFrame());
  cv::Mat painted(kH, kW, CV_8UC1, cv::Scalar(0));
  painted.colRange(0, 8).setTo(1);
  ASSERT_TRUE(w.crayonPane()->startFrom(painted, "paint"));
  // The other drive is opened once three frames are written, while the run goes on.
  bool opened = false;
  bool runningAfterOpen = true;
  std::vector<int> framesAtOpen;
  int job = 0;
  QObject::connect(w.jobs(), &JobRunner::jobProgress, &w, [&](int id, qint64 done, qint64) {
    if (opened || id != job || done < 3) return;
    opened = w.openDrive(qpath(other), true);
    runningAfterOpen = !w.jobs()->title(job).isEmpty();
    framesAtOpen = store.maskFrames();
  });
  job = w.propagateMask(1000);
  ASSERT_GT(job, 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return opened; }, 20000));
  EXPECT_FALSE(runningAfterOpen);  // ended before openDrive() returned
  EXPECT_EQ(QFileInfo(qpath(w.session()->drive()->dir())).canonicalFilePath(), QFileInfo(qpath(other)).canonicalFilePath());
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.jobs()->runningCount() == 0; }, 20000));
  QCoreApplication::processEvents();
  // Nothing was written into the old drive after it was let go of; what was is whole, in a row.
  const std::vector<int> frames = store.maskFrames();
  EXPECT_EQ(frames, framesAtOpen);
  ASSERT_GE(frames.size(), 4u);
  EXPECT_LT(frames.size(), 598u);
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i], 2 + static_cast<int>(i));
  EXPECT_TRUE(AnnotationStore(other / "annotations").maskFrames().empty());
}

TEST(WorkbenchGuidance, StartsTheMaskFromTheGridOfTheFramesClass) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 30, cv::Size(kW, kH));
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  PGridSet set;
  cv::Mat centre(kH, kW, CV_8UC1, cv::Scalar(1));
  centre.rowRange(0, 22).setTo(2);
  cv::Mat right(kH, kW, CV_8UC1, cv::Scalar(2));
  set.add(0, centre);
  set.add(3, right);
  w.gridsPane()->setGrids(set);
  w.gridsPane()->setCellSize(4);
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(12);
  ASSERT_TRUE(w.waitForFrame());
  QTest::keyClick(&w, Qt::Key_G);  // no movement known: the Center grid
  cv::Mat got = w.crayonPane()->canvas()->mask().clone();
  EXPECT_EQ(got.at<uchar>(30, 5), 1);
  EXPECT_EQ(got.at<uchar>(5, 5), 2);
  EXPECT_EQ(got.at<uchar>(21, 5), 0);  // cell rows 20–23 mix both: unsure at 0.9
  w.session()->setDetectedMovement({shiftEstimate(12, 6.0)});  // Right3 on a 64-px frame
  QTest::keyClick(&w, Qt::Key_G);
  EXPECT_EQ(digihead::test::countValue(w.crayonPane()->canvas()->mask(), 2), kW * kH);
}

TEST(WorkbenchGuidance, GridsAndEvaluateTabsFollowTheCurrentFrame) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 30, cv::Size(kW, kH));
  MainWindow w(&f.settings);
  w.resize(1300, 900);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  EXPECT_EQ(w.tabs()->count(), 4);
  QTest::keyClick(&w, Qt::Key_3, Qt::ControlModifier);
  EXPECT_EQ(w.tabs()->currentIndex(), MainWindow::kGridsPane);
  w.showFrame(9);
  ASSERT_TRUE(w.waitForFrame());
  ASSERT_FALSE(w.gridsPane()->overlayView()->image().isNull());
  EXPECT_EQ(qGreen(w.gridsPane()->overlayView()->image().pixel(2, 2)), 9);
  QTest::keyClick(&w, Qt::Key_4, Qt::ControlModifier);
  EXPECT_EQ(w.tabs()->currentIndex(), MainWindow::kEvaluatePane);
  const QString canonical = QFileInfo(qpath(f.drive)).canonicalFilePath();
  EXPECT_EQ(QFileInfo(w.evaluatePane()->trainDrive()).canonicalFilePath(), canonical);
  EXPECT_EQ(QFileInfo(w.evaluatePane()->testDrive()).canonicalFilePath(), canonical);
  w.showFrame(11);
  ASSERT_TRUE(w.waitForFrame());
  ASSERT_FALSE(w.evaluatePane()->preview()->image().isNull());
  EXPECT_EQ(qGreen(w.evaluatePane()->preview()->image().pixel(2, 2)), 11);
}

TEST(WorkbenchGuidance, TheShownFrameGetsTheDetectorsPointVectorsInTheBackground) {
  Fixture f;
  writePanDrive(f.drive, 12);
  MainWindow w(&f.settings);
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  MovementPane* pane = w.movementPane();
  auto vectorsOf = [&](int frame) {
    const MovementSuggestion* s = pane->suggestion(frame);
    return s ? static_cast<int>(s->vectors.size()) : -1;  // -1: no suggestion at all
  };
  const Drive drive = Drive::open(f.drive);
  const auto reference = detectDriveMovement(drive, "klt", DriveDetectionOptions{}, std::vector<int>{6, 8, 10}, {});

  // No drive-wide detection yet: the shown frame still gets a suggestion, with its vectors.
  w.showFrame(6);
  ASSERT_TRUE(w.waitForFrame());
  ASSERT_TRUE(QTest::qWaitFor([&] { return vectorsOf(6) > 0; }, 5000));
  const MovementSuggestion& s6 = *pane->suggestion(6);
  EXPECT_EQ(s6.estimate.shiftX, reference[0].shiftX);  // exactly the drive run's estimate
  EXPECT_EQ(vectorsOf(6), reference[0].points);
  int inliers = 0;
  for (const PointVector& v : s6.vectors) inliers += v.inlier;
  EXPECT_EQ(inliers, reference[0].inliers);
  ASSERT_TRUE(pane->currentView()->suggestion().has_value());
  EXPECT_EQ(pane->currentView()->suggestion()->vectors.size(), s6.vectors.size());  // drawn on frame t
  EXPECT_TRUE(pane->hasSuggestion());

  // Vectors are kept for the shown frame only.
  w.showFrame(8);
  ASSERT_TRUE(w.waitForFrame());
  ASSERT_TRUE(QTest::qWaitFor([&] { return vectorsOf(8) > 0; }, 5000));
  EXPECT_EQ(vectorsOf(6), -1);
  EXPECT_EQ(pane->suggestion(8)->estimate.shiftX, reference[1].shiftX);

  // Painting regions asks for no detection; back on the dots pane it comes.
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(10);
  ASSERT_TRUE(w.waitForFrame());
  QTest::qWait(50);
  EXPECT_TRUE(w.suggestionLoader()->idle());
  EXPECT_EQ(vectorsOf(10), -1);
  w.showPane(MainWindow::kMovementPane);
  ASSERT_TRUE(QTest::qWaitFor([&] { return vectorsOf(10) > 0; }, 5000));
  EXPECT_EQ(pane->suggestion(10)->estimate.shiftX, reference[2].shiftX);

  // With the overlay off nothing is detected.
  pane->setShowSuggestion(false);
  w.showFrame(4);
  ASSERT_TRUE(w.waitForFrame());
  QTest::qWait(50);
  EXPECT_TRUE(w.suggestionLoader()->idle());
  EXPECT_EQ(vectorsOf(4), -1);
  pane->setShowSuggestion(true);
  ASSERT_TRUE(QTest::qWaitFor([&] { return vectorsOf(4) > 0; }, 5000));
}

TEST(WorkbenchGuidance, DetectMovementRecalibratesTheDetectorFromTheSavedHandDots) {
  Fixture f;
  writePanDrive(f.drive, 24);
  const Drive drive = Drive::open(f.drive);
  const auto klt = detectDriveMovement(drive, "klt", DriveDetectionOptions{}, FrameRange{}, {});
  // Dots where the content really went, 1.5 × what klt measures (a detector
  // short by a third, as a calibration corrects), on every other frame.
  MovementDots dots;
  const double cx = (320 - 1) / 2.0, cy = (240 - 1) / 2.0;
  std::set<int> dotFrames;
  for (std::size_t i = 0; i < klt.size(); i += 2)
    if (klt[i].valid()) {
      dots.set({klt[i].frame, cx + 1.5 * klt[i].shiftX, cy, {}});
      dotFrames.insert(klt[i].frame);
    }
  ASSERT_GE(dots.size(), 10u);
  AnnotationStore(f.drive / "annotations").writeMovement(dots);
  const auto core = visualMethodEstimates(drive, "klt-cal", FrameRange{}, CalibratedMethodOptions{}, {});
  const MovementCalibration onAll = MovementCalibration::fit(goldFromDots(dots, {320, 240}), klt);

  MainWindow w(&f.settings);
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  ASSERT_GT(w.session()->detectMovement(), 0);  // the default: klt-cal
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.session()->recalibrations() == 1; }, 10000)) << w.session()->recalibrations();
  w.jobs()->waitForAll();
  ASSERT_TRUE(w.session()->detectionCalibration().has_value()) << w.lastError().toStdString();
  EXPECT_EQ(w.session()->detectionCalibration()->rotationGain(), onAll.rotationGain());
  EXPECT_EQ(w.session()->detectionCalibration()->dots(), dots.size());
  ASSERT_EQ(w.session()->detectedMovement().size(), core.size());
  int moved = 0, withoutDot = 0;
  for (std::size_t i = 0; i < klt.size(); ++i) {
    const MovementEstimate& shown = w.session()->detectedMovement().at(klt[i].frame);
    ASSERT_EQ(shown.valid(), klt[i].valid()) << klt[i].frame;
    if (!klt[i].valid()) continue;
    EXPECT_EQ(shown.shiftX, onAll.apply(klt[i]).shiftX) << klt[i].frame;  // klt through the gains of all dots
    if (!dotFrames.count(klt[i].frame)) {
      EXPECT_EQ(shown.shiftX, core[i].shiftX) << klt[i].frame;  // core's klt-cal, bit for bit, off the dots
      ++withoutDot;
    }
    if (shown.shiftX < klt[i].shiftX - 0.5 || shown.shiftX > klt[i].shiftX + 0.5) ++moved;
  }
  EXPECT_GE(withoutDot, 5);
  EXPECT_GT(moved, 15);  // and not klt's own answer: pulled towards the dots
  // The shown frame's point vectors still come from the detector itself.
  EXPECT_EQ(w.suggestionLoader()->method(), "klt");

  // Dots placed afterwards refit the gains with no new detection: three more
  // frames whose content went 2.5 × klt's shift pull the gain up.
  const double before = w.session()->detectionCalibration()->rotationGain();
  int placed = 0;
  for (std::size_t i = 1; i < klt.size() && placed < 3; i += 2) {
    if (!klt[i].valid()) continue;
    w.showFrame(klt[i].frame);
    ASSERT_TRUE(w.waitForFrame());
    w.movementPane()->placeDot({cx + 2.5 * klt[i].shiftX, cy});
    ++placed;
  }
  ASSERT_EQ(placed, 3);
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.session()->detectionCalibration()->dots() == dots.size() + 3; }, 10000)) << w.session()->detectionCalibration()->dots();
  w.jobs()->waitForAll();
  EXPECT_GE(w.session()->recalibrations(), 2);
  const MovementCalibration refit = MovementCalibration::fit(goldFromDots(w.session()->movementDots(), {320, 240}), klt);
  EXPECT_EQ(w.session()->detectionCalibration()->rotationGain(), refit.rotationGain());
  EXPECT_GT(refit.rotationGain(), before + 0.01);
  for (const MovementEstimate& e : klt) {
    if (!e.valid()) continue;
    EXPECT_EQ(w.session()->detectedMovement().at(e.frame).shiftX, refit.apply(e).shiftX) << e.frame;
  }
  const int refits = w.session()->recalibrations();

  // Asking for plain klt gives klt, and dots no longer refit anything.
  ASSERT_GT(w.session()->detectMovement("klt"), 0);
  w.jobs()->waitForAll();
  EXPECT_EQ(w.session()->detectedMovement().at(klt[10].frame).shiftX, klt[10].shiftX);
  EXPECT_FALSE(w.session()->detectionCalibration().has_value());
  w.showFrame(klt[5].frame);
  ASSERT_TRUE(w.waitForFrame());
  w.movementPane()->placeDot({cx + 3 * klt[5].shiftX, cy});
  QTest::qWait(600);  // longer than the refit's pause
  w.jobs()->waitForAll();
  EXPECT_EQ(w.session()->recalibrations(), refits);
  EXPECT_EQ(w.session()->detectedMovement().at(klt[5].frame).shiftX, klt[5].shiftX);
}

namespace {

/// Replaces frame `frame` of an image drive with bytes no decoder reads.
void corruptFrame(const std::filesystem::path& drive, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.png", frame);
  digihead::test::writeText(drive / "frames" / name, "not a png");
}

/// Every label of `w`'s text joined (what the pane says, wherever it says it).
QString labelsOf(const QWidget* w) {
  QStringList texts;
  for (const QLabel* l : w->findChildren<QLabel*>()) texts << l->text();
  return texts.join('\n');
}

}  // namespace

TEST(WorkbenchGuidance, AnUnreadableFrameIsNamedOnTheMovementPaneAndTheDetectionSkipsIt) {
  Fixture f;
  writePanDrive(f.drive, 24);
  corruptFrame(f.drive, 12);
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  // Frame 11 prefetches 12, which fails before it is shown: stepping onto it must still say why it is blank.
  w.showFrame(11);
  ASSERT_TRUE(w.waitForFrame());
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.frameLoader()->error(12).isEmpty(); }, 5000));
  w.showFrame(12);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_TRUE(labelsOf(w.movementPane()).contains("Frame 12 cannot be read")) << labelsOf(w.movementPane()).toStdString();
  // Its partner t + lag shows the same on the left.
  w.showFrame(14);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_TRUE(labelsOf(w.movementPane()).contains("Frame 12 cannot be read")) << labelsOf(w.movementPane()).toStdString();
  w.showFrame(16);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_FALSE(labelsOf(w.movementPane()).contains("cannot be read"));

  // Ctrl+D detects the rest of the drive and reports what it skipped.
  w.jobs()->waitForAll();
  ASSERT_GT(w.session()->detectMovement("klt"), 0);
  w.jobs()->waitForAll();
  EXPECT_TRUE(w.lastError().isEmpty()) << w.lastError().toStdString();
  ASSERT_EQ(w.session()->detectedMovement().size(), 24u);
  EXPECT_TRUE(w.session()->detectedMovement().at(10).valid());
  EXPECT_FALSE(w.session()->detectedMovement().at(12).valid());
  const QString status = w.statusBar()->currentMessage();
  EXPECT_TRUE(status.contains("skipped 1 unreadable frame: 12")) << status.toStdString();
}

TEST(WorkbenchGuidance, AFrameWithoutItsPartnerTMinusLagIsNotDueAndRefusesADot) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 250, cv::Size(kW, kH));  // lag 10
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  EXPECT_EQ(w.session()->framesDue(false), (std::vector<int>{100, 200}));  // frame 0 has no frame −10
  EXPECT_EQ(w.session()->framesDue(true), (std::vector<int>{0, 100, 200}));  // a mask needs no partner
  EXPECT_EQ(w.currentFrame(), 0);
  QTest::keyClick(&w, Qt::Key_N);
  EXPECT_EQ(w.currentFrame(), 100);
  w.showFrame(3);
  ASSERT_TRUE(w.waitForFrame());
  MovementFrameView* view = w.movementPane()->currentView();
  QTest::mouseClick(view, Qt::LeftButton, {}, view->rect().center());
  EXPECT_EQ(w.session()->movementDots().size(), 0u);
  EXPECT_EQ(AnnotationStore(f.drive / "annotations").readMovement().size(), 0u);
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("frame t − 10 is not in the drive"))
      << w.statusBar()->currentMessage().toStdString();
  // From frame 10 on, the partner exists and the dot is taken.
  w.showFrame(10);
  ASSERT_TRUE(w.waitForFrame());
  QTest::mouseClick(view, Qt::LeftButton, {}, view->rect().center());
  EXPECT_EQ(w.session()->movementDots().size(), 1u);
}

TEST(WorkbenchGuidance, CopyWithoutAnEarlierMaskAndCarryWithoutADetectionSayWhy) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 30, cv::Size(kW, kH));
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  w.showPane(MainWindow::kRegionsPane);
  w.showFrame(8);
  ASSERT_TRUE(w.waitForFrame());
  w.statusBar()->clearMessage();
  QTest::keyClick(&w, Qt::Key_P);
  EXPECT_EQ(w.statusBar()->currentMessage(), "No earlier region mask to copy.");
  EXPECT_EQ(w.crayonPane()->undoStack()->count(), 0);
  // With an earlier mask but no detection, C has no movement to shift it by.
  AnnotationStore(f.drive / "annotations").writeMask(5, cv::Mat::ones(kH, kW, CV_8UC1));
  w.statusBar()->clearMessage();
  QTest::keyClick(&w, Qt::Key_C);
  EXPECT_EQ(w.statusBar()->currentMessage(),
            "No detected movement to carry the mask by: detect movement (Ctrl+D) first, or copy it unshifted (P).");
  EXPECT_EQ(w.crayonPane()->undoStack()->count(), 0);
  QTest::keyClick(&w, Qt::Key_P);
  EXPECT_EQ(w.crayonPane()->undoStack()->count(), 1);
}

TEST(WorkbenchGuidance, TheDetectionIsKeptInTheDrivesCacheAndReloadedWhileStillValid) {
  Fixture f;
  writePanDrive(f.drive, 12);
  const std::filesystem::path file = f.drive / "cache" / "detection_klt.csv";
  std::map<int, MovementEstimate> detected;
  {
    MainWindow w(&f.settings);
    ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
    w.jobs()->waitForAll();
    ASSERT_GT(w.session()->detectMovement(), 0);  // klt-cal: its base, klt, is what is kept
    w.jobs()->waitForAll();
    ASSERT_TRUE(QTest::qWaitFor([&] { return w.session()->detectionCalibration().has_value(); }, 5000));
    w.jobs()->waitForAll();
    detected = w.session()->detectedMovement();
    ASSERT_EQ(detected.size(), 12u);
  }
  // In the format `digihead-cli detect --out` writes, outside annotations/ and truth/.
  ASSERT_TRUE(std::filesystem::exists(file));
  const std::vector<DetectionRow> rows = readDetections(file);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[6].estimate.shiftX, detected.at(6).shiftX);  // no dots: klt-cal is klt
  {
    MainWindow w(&f.settings);
    ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
    ASSERT_TRUE(QTest::qWaitFor([&] { return w.session()->detectedMovement().size() == 12u; }, 5000));
    w.jobs()->waitForAll();
    for (const auto& [frame, e] : detected) {
      const MovementEstimate& got = w.session()->detectedMovement().at(frame);
      EXPECT_EQ(got.valid(), e.valid()) << frame;
      if (e.valid()) {
        EXPECT_EQ(got.shiftX, e.shiftX) << frame;
      }
      EXPECT_EQ(got.flags, e.flags) << frame;
    }
    EXPECT_TRUE(w.session()->detectionCalibration().has_value());  // refitted on the dots, as after Ctrl+D
    EXPECT_EQ(w.timeline()->detectedClasses().size(), 10u);
  }
  // Frames added since: the kept detection no longer covers the drive and is not used.
  cv::imwrite((f.drive / "frames" / "000012.png").string(), cv::imread((f.drive / "frames" / "000011.png").string()));
  {
    MainWindow w(&f.settings);
    ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
    w.jobs()->waitForAll();
    QCoreApplication::processEvents();
    EXPECT_TRUE(w.session()->detectedMovement().empty());
  }
}

TEST(MaskPropagationRun, TheMessageSaysWhatWasWrittenAndWhyTheRunStopped) {
  PropagationRun run;
  run.frame = 10;
  run.driveEnd = 99;
  run.written = 10;
  EXPECT_EQ(propagationMessage(run), "Frames 11–20 got frame 10's mask.");
  run.written = 1;
  run.end = {PropagationStop::HandMask, 12, 1};
  EXPECT_EQ(propagationMessage(run), "Frame 11 got frame 10's mask; stopped at frame 12, which has a hand mask (kept).");
  run.written = 3;
  run.end = {PropagationStop::DriveEnd, 13, 3};  // frame 14 is missing, the drive goes on to 99
  EXPECT_EQ(propagationMessage(run), "Frames 11–13 got frame 10's mask; stopped before frame 14, missing from the drive.");
  run.end = {PropagationStop::DriveEnd, 99, 3};
  EXPECT_EQ(propagationMessage(run), "Frames 11–13 got frame 10's mask; stopped at the end of the drive (frame 99).");
  run.written = 0;
  run.end = {PropagationStop::Cancelled, 11, 0};
  run.result.outcome = JobResult::Outcome::Cancelled;
  EXPECT_EQ(propagationMessage(run), "No frame got frame 10's mask; cancelled before frame 11.");
  run.end = {PropagationStop::Count, -1, 0};  // the stop came after the last write
  EXPECT_EQ(propagationMessage(run), "No frame got frame 10's mask; cancelled.");
  run.result = {JobResult::Outcome::Failed, {}, "disk full"};
  EXPECT_EQ(propagationMessage(run), "No frame got frame 10's mask; propagation failed: disk full");
}
