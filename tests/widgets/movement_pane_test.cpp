#include <gtest/gtest.h>

#include <QUndoStack>

#include "actions/workbench_settings.h"
#include "drive/annotation_store.h"
#include "jobs/job_runner.h"
#include "main_window.h"
#include "panes/movement_pane.h"
#include "session/drive_session.h"
#include "test_support.h"
#include "views/overlay_colors.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

// A pane on a session's open 200×100 drive (lag 10) whose frame-t view maps
// widget pixels 1:1 onto the frame.
struct PaneFixture {
  digihead::test::TempDir tmp;
  AnnotationStore store{tmp / "drive" / "annotations"};
  JobRunner jobs;
  DriveSession session{&jobs};
  MovementPane pane{&session};
  QImage frame{200, 100, QImage::Format_RGB32};

  PaneFixture() {
    digihead::test::writeImageDrive(tmp / "drive", 0, 43, cv::Size(200, 100));
    session.adopt(session.load(qpath(tmp / "drive")));
    frame.fill(QColor(40, 40, 40));
    pane.setFrames(42, frame, frame);
    pane.currentView()->setFixedSize(200, 100);
    pane.previousView()->setFixedSize(200, 100);
    pane.show();
  }
  MovementFrameView* view() { return pane.currentView(); }
};

}  // namespace

TEST(MovementPane, ClickingFrameTWritesTheDotToMovementCsv) {
  PaneFixture f;
  QTest::mouseClick(f.view(), Qt::LeftButton, {}, QPoint(130, 40));
  const MovementDots saved = f.store.readMovement();
  ASSERT_EQ(saved.size(), 1u);
  const MovementDot* d = saved.find(42);
  ASSERT_NE(d, nullptr);
  EXPECT_DOUBLE_EQ(d->x, 130);
  EXPECT_DOUBLE_EQ(d->y, 40);
  EXPECT_EQ(f.pane.undoStack()->count(), 1);
  EXPECT_EQ(digihead::test::readText(f.store.movementPath()), "frame,dot_x,dot_y\n42,130,40\n");
}

TEST(MovementPane, DragAdjustsTheDotInOneUndoStep) {
  PaneFixture f;
  QTest::mousePress(f.view(), Qt::LeftButton, {}, QPoint(100, 50));
  QTest::mouseMove(f.view(), QPoint(120, 52));
  QTest::mouseMove(f.view(), QPoint(150, 55));
  QTest::mouseRelease(f.view(), Qt::LeftButton, {}, QPoint(151, 55));
  const MovementDot* d = f.session.movementDots().find(42);
  ASSERT_NE(d, nullptr);
  EXPECT_DOUBLE_EQ(d->x, 151);
  EXPECT_DOUBLE_EQ(d->y, 55);
  EXPECT_EQ(f.pane.undoStack()->count(), 1);
  // A second click moves it; undo goes back to the first position, and the file follows.
  QTest::mouseClick(f.view(), Qt::LeftButton, {}, QPoint(60, 30));
  EXPECT_EQ(f.pane.undoStack()->count(), 2);
  f.pane.undoStack()->undo();
  EXPECT_DOUBLE_EQ(f.store.readMovement().find(42)->x, 151);
}

TEST(MovementPane, DeleteRemovesTheDotAndUndoBringsItBack) {
  PaneFixture f;
  QTest::mouseClick(f.view(), Qt::LeftButton, {}, QPoint(10, 20));
  ASSERT_TRUE(f.pane.deleteDot());
  EXPECT_EQ(f.store.readMovement().size(), 0u);
  EXPECT_FALSE(f.pane.deleteDot());
  f.pane.undoStack()->undo();
  EXPECT_EQ(f.store.readMovement().size(), 1u);
}

TEST(MovementPane, AcceptingASuggestionPlacesItsDotAndAsksToMoveOn) {
  PaneFixture f;
  int advances = 0;
  QObject::connect(&f.pane, &MovementPane::advanceRequested, [&] { ++advances; });
  EXPECT_FALSE(f.pane.acceptSuggestion());
  MovementSuggestion s;
  s.estimate.frame = 42;
  s.estimate.shiftX = -23.5;
  s.estimate.shiftY = 2;
  s.vectors = {{QPointF(90, 50), QPointF(70, 52), true}, {QPointF(30, 30), QPointF(90, 10), false}};
  f.pane.setSuggestion(42, s);
  ASSERT_TRUE(f.pane.acceptSuggestion());
  const MovementDots saved = f.store.readMovement();  // find() points into it: keep it alive
  const MovementDot* d = saved.find(42);
  ASSERT_NE(d, nullptr);
  EXPECT_DOUBLE_EQ(d->x, 99.5 - 23.5);  // centre of a 200-px frame is 99.5
  EXPECT_DOUBLE_EQ(d->y, 49.5 + 2);
  EXPECT_EQ(advances, 1);
}

TEST(MovementPane, GrabShowsCentreLineDotAndVectorsInTheirColours) {
  PaneFixture f;
  f.pane.setShowBands(false);
  MovementSuggestion s;
  s.estimate.shiftX = 60;
  s.estimate.shiftY = 0;
  s.vectors = {{QPointF(20, 80), QPointF(60, 80), true}, {QPointF(20, 90), QPointF(60, 90), false}};
  f.pane.setSuggestion(42, s);
  QTest::mouseClick(f.view(), Qt::LeftButton, {}, QPoint(40, 50));  // below the caption
  const QImage img = f.view()->grab().toImage();
  ASSERT_EQ(img.size(), QSize(200, 100));
  auto near = [](QRgb a, const QColor& b) {
    return std::abs(qRed(a) - b.red()) < 40 && std::abs(qGreen(a) - b.green()) < 40 && std::abs(qBlue(a) - b.blue()) < 40;
  };
  EXPECT_TRUE(near(img.pixel(40, 50), kDotColor));
  EXPECT_TRUE(near(img.pixel(100, 70), kCentreLineColor) || near(img.pixel(99, 70), kCentreLineColor));
  EXPECT_TRUE(near(img.pixel(40, 80), kInlierColor));
  EXPECT_TRUE(near(img.pixel(40, 90), kOutlierColor));
  EXPECT_TRUE(near(img.pixel(170, 5), QColor(40, 40, 40)));  // untouched frame pixels
  // The frame t−lag view has the centre line too, and no dot.
  const QImage prev = f.pane.previousView()->grab().toImage();
  EXPECT_TRUE(near(prev.pixel(100, 70), kCentreLineColor) || near(prev.pixel(99, 70), kCentreLineColor));
  EXPECT_FALSE(near(prev.pixel(40, 50), kDotColor));
}

TEST(MovementPane, ClassBandsFollowTheSettings) {
  PaneFixture f;
  f.pane.show();
  const QImage without = [&] {
    f.pane.setShowBands(false);
    return f.view()->grab().toImage();
  }();
  f.pane.setShowBands(true);
  const QImage with = f.view()->grab().toImage();
  // Bands of a 640-reference scaled to 200 px: the centre band's edges at 99.5 ± 3.125.
  EXPECT_NE(with.pixel(96, 30), without.pixel(96, 30));
  EXPECT_EQ(with.pixel(50, 30), without.pixel(50, 30));
}

TEST(MovementPane, AcceptKeyInTheWindowMovesOnByTenFrames) {
  digihead::test::TempDir tmp;
  WorkbenchSettings settings(qpath(tmp / "s.ini"));
  digihead::test::writeImageDrive(tmp / "d", 0, 40, cv::Size(64, 48));
  MainWindow w(&settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(w.openDrive(qpath(tmp / "d"), true));
  ASSERT_TRUE(w.waitForFrame());
  w.showFrame(12);
  ASSERT_TRUE(w.waitForFrame());  // the pane acts on the frame it shows
  MovementSuggestion s;
  s.estimate.shiftX = 4;
  s.estimate.shiftY = 0;
  w.movementPane()->setSuggestion(12, s);
  QTest::keyClick(&w, Qt::Key_A);
  EXPECT_EQ(w.currentFrame(), 22);
  const MovementDots saved = AnnotationStore(tmp / "d" / "annotations").readMovement();
  const MovementDot* d = saved.find(12);
  ASSERT_NE(d, nullptr);
  EXPECT_DOUBLE_EQ(d->x, 31.5 + 4);
  // Delete in the window removes the dot of the current frame.
  w.showFrame(12);
  ASSERT_TRUE(w.waitForFrame());
  QTest::keyClick(&w, Qt::Key_Delete);
  EXPECT_EQ(AnnotationStore(tmp / "d" / "annotations").readMovement().size(), 0u);
}
