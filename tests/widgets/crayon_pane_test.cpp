#include <gtest/gtest.h>

#include <QAction>
#include <QCoreApplication>
#include <QLabel>
#include <QSlider>
#include <QTabWidget>
#include <QToolBar>
#include <QUndoStack>

#include "actions/workbench_actions.h"
#include "actions/workbench_settings.h"
#include "drive/annotation_store.h"
#include "main_window.h"
#include "panes/crayon_pane.h"
#include "session/appearance_assistant.h"
#include "test_support.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

struct PaneFixture {
  digihead::test::TempDir tmp;
  AnnotationStore store{tmp / "annotations"};
  AnnotationStore recovery{tmp / "annotations" / "recovery"};
  CrayonPane pane;
  QImage frame{120, 80, QImage::Format_RGB32};
  PaneFixture() {
    frame.fill(Qt::darkGray);
    pane.setStore(store, recovery, frame.size());
    pane.setFrame(7, frame);
    pane.canvas()->setFixedSize(120, 80);
    pane.canvas()->setBrushSize(11);
    pane.show();
  }
  void stroke(QPoint a, QPoint b) {
    QTest::mousePress(pane.canvas(), Qt::LeftButton, {}, a);
    QTest::mouseMove(pane.canvas(), b);
    QTest::mouseRelease(pane.canvas(), Qt::LeftButton, {}, b);
  }
};

}  // namespace

TEST(CrayonPane, SavesTheMaskAsAValidRegionPng) {
  PaneFixture f;
  f.stroke({10, 40}, {100, 40});
  EXPECT_TRUE(f.pane.hasUnsavedChanges());
  ASSERT_TRUE(f.pane.save());
  EXPECT_FALSE(f.pane.hasUnsavedChanges());
  const cv::Mat saved = readRegionMask(f.store.maskPath(7), cv::Size(120, 80));
  EXPECT_EQ(cv::countNonZero(saved != f.pane.canvas()->mask()), 0);
  EXPECT_EQ(saved.at<uchar>(40, 50), kSafe);
  EXPECT_EQ(f.store.maskFrames(), std::vector<int>{7});
}

TEST(CrayonPane, TheStatusSaysWhatWasLoadedOrSavedWithoutLookingAtTheDiskAgain) {
  PaneFixture f;
  auto* status = f.pane.findChild<QLabel*>("crayonStatus");
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->text().toStdString(), "Frame 7 · no mask yet");
  EXPECT_FALSE(f.pane.hasSavedMask());
  // A mask written by someone else after the frame was shown is not on the
  // canvas, so the status does not claim it (it looked once, at setFrame()).
  f.store.writeMask(7, cv::Mat(80, 120, CV_8UC1, cv::Scalar(kUnsafe)));
  f.stroke({10, 40}, {100, 40});
  EXPECT_EQ(status->text().toStdString(), "Frame 7 · unsaved changes");
  f.pane.undoStack()->undo();
  EXPECT_EQ(status->text().toStdString(), "Frame 7 · no mask yet");
  EXPECT_FALSE(f.pane.hasSavedMask());
  f.stroke({10, 40}, {100, 40});
  ASSERT_TRUE(f.pane.save());
  EXPECT_EQ(status->text().toStdString(), "Frame 7 · mask saved");
  EXPECT_TRUE(f.pane.hasSavedMask());
  f.pane.setFrame(8, f.frame);
  EXPECT_FALSE(f.pane.hasSavedMask());
  EXPECT_EQ(status->text().toStdString(), "Frame 8 · no mask yet");
  f.pane.setFrame(7, f.frame);
  EXPECT_TRUE(f.pane.hasSavedMask());
  EXPECT_EQ(status->text().toStdString(), "Frame 7 · mask saved");
}

TEST(CrayonPane, MovingToAnotherFrameSavesAndComingBackLoads) {
  PaneFixture f;
  f.stroke({10, 40}, {100, 40});
  f.pane.setFrame(8, f.frame);
  EXPECT_EQ(cv::countNonZero(f.pane.canvas()->mask()), 0);
  EXPECT_EQ(f.pane.undoStack()->count(), 0);
  EXPECT_TRUE(std::filesystem::exists(f.store.maskPath(7)));
  f.pane.setFrame(7, f.frame);
  EXPECT_EQ(f.pane.canvas()->mask().at<uchar>(40, 50), kSafe);
  EXPECT_FALSE(f.pane.hasUnsavedChanges());
}

TEST(CrayonPane, CopiesThePreviousAnnotatedFramesMask) {
  PaneFixture f;
  cv::Mat m = cv::Mat::zeros(80, 120, CV_8UC1);
  m(cv::Rect(0, 40, 120, 40)).setTo(kSafe);
  m(cv::Rect(0, 0, 20, 40)).setTo(kUnsafe);
  f.store.writeMask(3, m);
  f.store.writeMask(9, cv::Mat::ones(80, 120, CV_8UC1));  // later frame: not the one to copy
  f.pane.setFrame(6, f.frame);
  ASSERT_TRUE(f.pane.copyPreviousMask());
  EXPECT_EQ(cv::countNonZero(f.pane.canvas()->mask() != m), 0);
  EXPECT_EQ(f.pane.undoStack()->count(), 1);
  f.pane.undoStack()->undo();
  EXPECT_EQ(cv::countNonZero(f.pane.canvas()->mask()), 0);
  f.pane.setFrame(2, f.frame);
  EXPECT_FALSE(f.pane.copyPreviousMask());
}

TEST(CrayonPane, UnsavedWorkIsWrittenToARecoveryFileAndOfferedBack) {
  cv::Mat painted;
  digihead::test::TempDir keep;
  {
    PaneFixture f;
    f.stroke({10, 20}, {60, 20});
    f.pane.writeRecovery();
    ASSERT_TRUE(std::filesystem::exists(f.recovery.maskPath(7)));
    EXPECT_FALSE(std::filesystem::exists(f.store.maskPath(7)));  // not saved for real
    painted = f.pane.canvas()->mask().clone();
    // "Crash": a new pane on the same folders finds the recovery copy.
    CrayonPane next;
    next.setStore(f.store, f.recovery, f.frame.size());
    EXPECT_EQ(next.recoverableFrames(), std::vector<int>{7});
    next.setFrame(7, f.frame);
    ASSERT_TRUE(next.restoreRecovery());
    EXPECT_EQ(cv::countNonZero(next.canvas()->mask() != painted), 0);
    EXPECT_TRUE(next.hasUnsavedChanges());
    ASSERT_TRUE(next.save());
    EXPECT_TRUE(next.recoverableFrames().empty());  // saving removes the recovery copy
  }
}

TEST(CrayonPane, ShowingTheSameFrameAgainKeepsItsUnsavedPainting) {
  // The window can hand the pane its current frame again (back to it before the next frame decoded).
  PaneFixture f;
  f.stroke({10, 40}, {100, 40});
  f.pane.setFrame(7, f.frame);
  EXPECT_TRUE(f.pane.hasUnsavedChanges());
  EXPECT_EQ(f.pane.canvas()->mask().at<uchar>(40, 50), kSafe);
  EXPECT_EQ(f.pane.undoStack()->count(), 1);
  EXPECT_FALSE(std::filesystem::exists(f.store.maskPath(7)));
}

TEST(CrayonPane, LeavingAFrameWhoseSaveFailsParksItsPaintingInTheRecoveryCopy) {
  PaneFixture f;
  digihead::test::writeText(f.store.regionsDir(), "a file where the masks' folder should be");
  QStringList errors;
  QObject::connect(&f.pane, &CrayonPane::saveFailed, [&](const QString& m) { errors << m; });
  f.stroke({10, 40}, {100, 40});
  const cv::Mat painted = f.pane.canvas()->mask().clone();
  f.pane.setFrame(8, f.frame);  // the save fails; no recovery copy was due yet (5 s timer)
  EXPECT_EQ(errors.size(), 1);
  ASSERT_EQ(f.pane.recoverableFrames(), std::vector<int>{7});
  EXPECT_EQ(cv::countNonZero(f.recovery.readMask(7, cv::Size(120, 80)) != painted), 0);
}

TEST(CrayonPane, UndoingBackToTheSavedMaskRemovesItsRecoveryCopyOnly) {
  PaneFixture f;
  f.stroke({10, 40}, {100, 40});
  f.pane.writeRecovery();
  ASSERT_EQ(f.pane.recoverableFrames(), std::vector<int>{7});
  f.pane.undoStack()->undo();  // back to the saved (here: empty) mask
  EXPECT_TRUE(f.pane.recoverableFrames().empty());
  f.pane.undoStack()->redo();
  f.pane.writeRecovery();
  EXPECT_EQ(f.pane.recoverableFrames(), std::vector<int>{7});
  f.pane.discardChanges();
  // A copy left by an earlier session stays when this session paints and undoes on its frame.
  cv::Mat earlier = cv::Mat::zeros(80, 120, CV_8UC1);
  earlier(cv::Rect(0, 0, 30, 30)).setTo(kUnsafe);
  f.recovery.writeMask(9, earlier);
  f.pane.setFrame(9, f.frame);
  f.stroke({10, 60}, {100, 60});
  f.pane.undoStack()->undo();
  EXPECT_EQ(f.pane.recoverableFrames(), std::vector<int>{9});
  ASSERT_TRUE(f.pane.restoreRecovery());
  EXPECT_EQ(cv::countNonZero(f.pane.canvas()->mask() != earlier), 0);
}

TEST(CrayonPane, ClosingWithUnsavedChangesAsks) {
  digihead::test::TempDir tmp;
  WorkbenchSettings settings(qpath(tmp / "s.ini"));
  digihead::test::writeImageDrive(tmp / "d", 0, 5, cv::Size(64, 48));
  MainWindow w(&settings);
  w.show();
  ASSERT_TRUE(digihead::test::openAndWait(w, tmp / "d"));
  w.showPane(1);
  w.crayonPane()->canvas()->paintSegment({10, 10}, {20, 10});
  w.crayonPane()->canvas()->replaceMask(w.crayonPane()->canvas()->mask(), "paint");
  ASSERT_TRUE(w.crayonPane()->hasUnsavedChanges());
  int asked = 0;
  w.setUnsavedPrompt([&](const QString&) {
    ++asked;
    return QMessageBox::Cancel;
  });
  EXPECT_FALSE(w.close());
  EXPECT_EQ(asked, 1);
  EXPECT_TRUE(w.isVisible());
  w.setUnsavedPrompt([&](const QString&) {
    ++asked;
    return QMessageBox::Save;
  });
  EXPECT_TRUE(w.close());
  EXPECT_EQ(asked, 2);
  const cv::Mat saved = AnnotationStore(tmp / "d" / "annotations").readMask(0, cv::Size(64, 48));
  EXPECT_EQ(saved.at<uchar>(10, 15), kSafe);
}

TEST(CrayonPane, ToolKeysBrushKeysAndHideKeyWorkInTheWindow) {
  digihead::test::TempDir tmp;
  WorkbenchSettings settings(qpath(tmp / "s.ini"));
  digihead::test::writeImageDrive(tmp / "d", 0, 5, cv::Size(64, 48));
  MainWindow w(&settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(digihead::test::openAndWait(w, tmp / "d"));
  w.showPane(1);
  CrayonCanvas* c = w.crayonPane()->canvas();
  QTest::keyClick(&w, Qt::Key_2);
  EXPECT_EQ(c->label(), kUnsafe);
  QTest::keyClick(&w, Qt::Key_E);
  EXPECT_EQ(c->label(), kUnannotated);
  QTest::keyClick(&w, Qt::Key_1);
  EXPECT_EQ(c->label(), kSafe);
  c->setBrushSize(24);
  QTest::keyClick(&w, Qt::Key_BracketRight);
  EXPECT_EQ(c->brushSize(), 27);
  QTest::keyClick(&w, Qt::Key_BracketLeft);
  EXPECT_EQ(c->brushSize(), 24);
  EXPECT_EQ(settings.brushSize(), 24);  // persisted
  QTest::keyClick(&w, Qt::Key_H);
  EXPECT_FALSE(c->overlayVisible());
  QTest::keyClick(&w, Qt::Key_H);
  EXPECT_TRUE(c->overlayVisible());
  QTest::keyClick(&w, Qt::Key_F);
  EXPECT_TRUE(c->fillClosedStrokes());
}

namespace {

/// Where each crayon tool sits in the window.
std::vector<int> toolPositions(MainWindow& w) {
  std::vector<int> xs;
  QToolBar* bar = w.crayonPane()->toolBar();
  for (QAction* a : bar->actions()) {
    QWidget* b = bar->widgetForAction(a);
    xs.push_back(b && b->isVisible() ? b->mapTo(&w, QPoint(0, 0)).x() : -1);
  }
  xs.push_back(w.crayonPane()->opacitySlider()->mapTo(&w, QPoint(0, 0)).x());
  return xs;
}

}  // namespace

TEST(CrayonPane, TheToolBarStaysPutWhileTheMaskStatusChangesAndFitsAt1024px) {
  digihead::test::TempDir tmp;
  WorkbenchSettings settings(qpath(tmp / "s.ini"));
  digihead::test::writeImageDrive(tmp / "d", 0, 5, cv::Size(64, 48));
  MainWindow w(&settings);
  w.resize(1024, 700);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_EQ(w.width(), 1024);
  ASSERT_TRUE(digihead::test::openAndWait(w, tmp / "d"));
  w.showPane(MainWindow::kRegionsPane);
  digihead::test::settleLayouts();
  const std::vector<int> noMask = toolPositions(w);  // "no mask yet"
  // Every tool is on the bar, none in the » overflow.
  QToolBar* bar = w.crayonPane()->toolBar();
  for (QAction* a : bar->actions()) {
    QWidget* b = bar->widgetForAction(a);
    ASSERT_NE(b, nullptr) << a->objectName().toStdString();
    EXPECT_TRUE(b->isVisible()) << a->objectName().toStdString();
    EXPECT_LE(b->mapTo(bar, QPoint(b->width(), 0)).x(), bar->width()) << a->objectName().toStdString();
  }
  w.crayonPane()->canvas()->paintSegment({10, 10}, {20, 10});
  w.crayonPane()->canvas()->replaceMask(w.crayonPane()->canvas()->mask(), "paint");
  ASSERT_TRUE(w.crayonPane()->hasUnsavedChanges());
  digihead::test::settleLayouts();
  EXPECT_EQ(toolPositions(w), noMask);  // "unsaved changes"
  ASSERT_TRUE(w.crayonPane()->save());
  digihead::test::settleLayouts();
  EXPECT_EQ(toolPositions(w), noMask);  // "mask saved"
}

namespace {

// Two 5-frame drives, a and b, and the settings of a workbench to open them in.
struct TwoDrives {
  digihead::test::TempDir tmp;
  WorkbenchSettings settings{qpath(tmp / "s.ini")};
  std::filesystem::path a = tmp / "a", b = tmp / "b";
  TwoDrives() {
    digihead::test::writeImageDrive(a, 0, 5, cv::Size(64, 48));
    digihead::test::writeImageDrive(b, 0, 5, cv::Size(64, 48));
  }
};

}  // namespace

TEST(CrayonPane, OpeningAnotherDriveAsksAboutUnsavedChangesAsClosingDoes) {
  TwoDrives d;
  MainWindow w(&d.settings);
  w.show();
  ASSERT_TRUE(digihead::test::openAndWait(w, d.a));
  w.showPane(MainWindow::kRegionsPane);
  auto paint = [&] {
    w.crayonPane()->canvas()->paintSegment({10, 10}, {20, 10});
    w.crayonPane()->canvas()->replaceMask(w.crayonPane()->canvas()->mask(), "paint");
  };
  paint();
  QMessageBox::StandardButton answer = QMessageBox::Cancel;
  int asked = 0;
  w.setUnsavedPrompt([&](const QString&) {
    ++asked;
    return answer;
  });
  const AnnotationStore a(d.a / "annotations");
  // Cancel: the drive and its painting stay.
  EXPECT_FALSE(w.openDrive(qpath(d.b), true));
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(w.drive()->name(), "a");
  EXPECT_TRUE(w.crayonPane()->hasUnsavedChanges());
  EXPECT_TRUE(a.maskFrames().empty());
  // Discard: nothing is written.
  answer = QMessageBox::Discard;
  ASSERT_TRUE(w.openDrive(qpath(d.b), true));
  EXPECT_EQ(asked, 2);
  EXPECT_EQ(w.drive()->name(), "b");
  EXPECT_TRUE(a.maskFrames().empty());
  // Save: written before the other drive opens.
  ASSERT_TRUE(digihead::test::openAndWait(w, d.a));
  paint();
  answer = QMessageBox::Save;
  ASSERT_TRUE(w.openDrive(qpath(d.b), true));
  EXPECT_EQ(asked, 3);
  EXPECT_EQ(a.maskFrames(), std::vector<int>{0});
  // Nothing unsaved: nothing asked.
  ASSERT_TRUE(w.openDrive(qpath(d.a), true));
  EXPECT_EQ(asked, 3);
}

TEST(CrayonPane, ANewDriveStartsWithTheDefaultToolsAndKeepsBrushAndOpacity) {
  TwoDrives d;
  MainWindow w(&d.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(digihead::test::openAndWait(w, d.a));
  w.showPane(MainWindow::kRegionsPane);
  CrayonCanvas* c = w.crayonPane()->canvas();
  QTest::keyClick(&w, Qt::Key_E);
  QTest::keyClick(&w, Qt::Key_F);
  QTest::keyClick(&w, Qt::Key_H);
  QTest::keyClick(&w, Qt::Key_I);
  c->setBrushSize(30);
  w.crayonPane()->setOverlayOpacity(0.3);
  ASSERT_EQ(c->label(), kUnannotated);
  ASSERT_TRUE(w.appearanceAssistant()->isEnabled());
  ASSERT_TRUE(digihead::test::openAndWait(w, d.b));
  // Modes reset: a new drive never opens erasing, filling, hidden or assisted.
  EXPECT_EQ(c->label(), kSafe);
  EXPECT_TRUE(w.actions()->toolSafe->isChecked());
  EXPECT_FALSE(w.actions()->toolEraser->isChecked());
  EXPECT_FALSE(c->fillClosedStrokes());
  EXPECT_FALSE(w.actions()->fillClosedStrokes->isChecked());
  EXPECT_TRUE(c->overlayVisible());
  EXPECT_FALSE(w.actions()->hideOverlay->isChecked());
  EXPECT_FALSE(w.appearanceAssistant()->isEnabled());
  EXPECT_FALSE(w.actions()->classifierAssist->isChecked());
  // Brush size and opacity are the user's preferences: kept (and saved in the settings).
  EXPECT_EQ(c->brushSize(), 30);
  EXPECT_EQ(w.crayonPane()->opacitySlider()->value(), 30);
  EXPECT_EQ(d.settings.brushSize(), 30);
}
