#include <gtest/gtest.h>

#include <QAction>
#include <QDialog>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QMenu>
#include <QMenuBar>
#include <QMimeData>
#include <QTabWidget>
#include <QTableWidget>
#include <QScreen>
#include <QUrl>

#include "actions/workbench_settings.h"
#include "drive/annotation_store.h"
#include "jobs/job_runner.h"
#include "main_window.h"
#include "panes/crayon_pane.h"
#include "panes/movement_pane.h"
#include "test_support.h"
#include "views/frame_view.h"
#include "views/timeline_widget.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

using WindowFixture = digihead::test::WorkbenchFixture;

}  // namespace

TEST(MainWindow, OpensDriveAndStepsThroughFramesWithTheKeyboard) {
  WindowFixture f;
  digihead::test::writeImageDrive(f.drive, 5, 250, cv::Size(64, 48));
  MainWindow w(&f.settings);
  w.resize(900, 700);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  EXPECT_EQ(w.currentFrame(), 5);
  QTest::keyClick(&w, Qt::Key_Right);
  EXPECT_EQ(w.currentFrame(), 6);
  QTest::keyClick(&w, Qt::Key_Right, Qt::ShiftModifier);
  EXPECT_EQ(w.currentFrame(), 16);
  QTest::keyClick(&w, Qt::Key_Left, Qt::ShiftModifier);
  EXPECT_EQ(w.currentFrame(), 6);
  QTest::keyClick(&w, Qt::Key_PageDown);
  EXPECT_EQ(w.currentFrame(), 106);
  QTest::keyClick(&w, Qt::Key_PageUp);
  EXPECT_EQ(w.currentFrame(), 6);
  QTest::keyClick(&w, Qt::Key_Left);
  QTest::keyClick(&w, Qt::Key_Left);  // clamps at the first frame
  EXPECT_EQ(w.currentFrame(), 5);
  QTest::keyClick(&w, Qt::Key_End);
  EXPECT_EQ(w.currentFrame(), 254);
  QTest::keyClick(&w, Qt::Key_Home);
  EXPECT_EQ(w.currentFrame(), 5);
  QTest::keyClick(&w, Qt::Key_End);
  ASSERT_TRUE(w.waitForFrame());  // frames are decoded off the GUI thread
  // The view shows the frame's own pixels: numberedFrame() encodes the frame number in the green channel.
  const QImage shown = w.frameView()->image();
  ASSERT_EQ(shown.size(), QSize(64, 48));
  EXPECT_EQ(qGreen(shown.pixel(10, 10)), 254);
  EXPECT_TRUE(w.statusText().contains("Frame 254"));
  EXPECT_EQ(w.timeline()->current(), 254);
}

TEST(MainWindow, JumpsToNextAndPreviousAnnotatedFrame) {
  WindowFixture f;
  digihead::test::writeImageDrive(f.drive, 0, 60, cv::Size(32, 24));
  AnnotationStore store(f.drive / "annotations");
  MovementDots dots;
  dots.set({20, 10, 10, {}});
  dots.set({45, 12, 10, {}});
  store.writeMovement(dots);
  store.writeMask(30, cv::Mat::ones(24, 32, CV_8UC1));
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  QTest::keyClick(&w, Qt::Key_Right, Qt::ControlModifier);
  EXPECT_EQ(w.currentFrame(), 20);
  QTest::keyClick(&w, Qt::Key_Right, Qt::ControlModifier);
  EXPECT_EQ(w.currentFrame(), 45);
  QTest::keyClick(&w, Qt::Key_Left, Qt::ControlModifier);
  EXPECT_EQ(w.currentFrame(), 20);
  // On the regions tab the region masks are the annotated frames.
  w.showPane(1);
  QTest::keyClick(&w, Qt::Key_Right, Qt::ControlModifier);
  EXPECT_EQ(w.currentFrame(), 30);
}

TEST(MainWindow, TimelineClickGoesToFrame) {
  WindowFixture f;
  digihead::test::writeImageDrive(f.drive, 0, 100, cv::Size(32, 24));
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  TimelineWidget* t = w.timeline();
  QTest::mouseClick(t, Qt::LeftButton, {}, QPoint(static_cast<int>(t->xOf(73)), t->height() / 2));
  EXPECT_EQ(w.currentFrame(), 73);
}

TEST(MainWindow, MalformedDriveShowsErrorInsteadOfCrashing) {
  WindowFixture f;
  digihead::test::writeText(f.drive / "drive.json", "{ not json");
  MainWindow w(&f.settings);
  EXPECT_FALSE(w.openDrive(qpath(f.drive), true));
  EXPECT_TRUE(w.lastError().contains("not valid JSON"));
  EXPECT_EQ(w.drive(), nullptr);
  EXPECT_TRUE(f.settings.recentDrives().isEmpty());
}

TEST(MainWindow, MalformedMovementFileIsReportedAndKeepsTheOpenDrive) {
  WindowFixture f;
  digihead::test::writeImageDrive(f.drive, 0, 10, cv::Size(32, 24));
  const auto bad = f.tmp / "bad";
  digihead::test::writeImageDrive(bad, 0, 10, cv::Size(32, 24));
  digihead::test::writeText(bad / "annotations" / "movement.csv", "frame,dot_x,dot_y\n3,abc,4\n");
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  EXPECT_FALSE(w.openDrive(qpath(bad), true));
  EXPECT_TRUE(w.lastError().contains("movement.csv"));
  EXPECT_TRUE(w.lastError().contains("line 2"));
  ASSERT_NE(w.drive(), nullptr);
  EXPECT_EQ(w.drive()->dir(), f.drive);
}

TEST(MainWindow, OpensWithinTheScreensAvailableArea) {
  // Offscreen's screen is 800×600, smaller than the preferred 1280×860: the
  // window must fit it (on a 1024×700 screen the class bands and the status
  // bar started off screen).
  WindowFixture f;
  MainWindow w(&f.settings);
  const QSize available = w.screen()->availableGeometry().size();
  ASSERT_LT(available.width(), 1280);
  EXPECT_EQ(w.size(), QSize(1280, 860).boundedTo(available));
}

TEST(MainWindow, OpensDriveDroppedOnTheWindowAndRemembersIt) {
  WindowFixture f;
  digihead::test::writeImageDrive(f.drive, 0, 3, cv::Size(32, 24));
  MainWindow w(&f.settings);
  w.show();
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(qpath(f.drive / "drive.json"))});
  QDragEnterEvent enter(QPoint(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &enter);
  EXPECT_TRUE(enter.isAccepted());
  QDropEvent drop(QPointF(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &drop);
  ASSERT_NE(w.drive(), nullptr);
  EXPECT_EQ(w.drive()->dir(), f.drive);
  ASSERT_EQ(f.settings.recentDrives().size(), 1);
  EXPECT_EQ(f.settings.recentDrives().front(), qpath(f.drive));

  // The recent-drives menu reopens it.
  const auto other = f.tmp / "other";
  digihead::test::writeImageDrive(other, 0, 3, cv::Size(32, 24));
  ASSERT_TRUE(digihead::test::openAndWait(w, other));
  auto* recent = w.findChild<QMenu*>("menuRecentDrives");
  ASSERT_NE(recent, nullptr);
  auto* second = recent->findChild<QAction*>("actionRecentDrive1");
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(second->data().toString(), qpath(f.drive));
  second->trigger();
  EXPECT_EQ(w.drive()->dir(), f.drive);
}

TEST(MainWindow, EveryActionHasAnObjectNameAndNoShortcutIsTakenTwice) {
  WindowFixture f;
  MainWindow w(&f.settings);
  QSet<QString> names;
  QSet<QString> keys;
  for (QAction* a : w.findChildren<QAction*>()) {
    if (a->shortcut().isEmpty()) continue;
    EXPECT_FALSE(a->objectName().isEmpty()) << a->text().toStdString();
    EXPECT_FALSE(names.contains(a->objectName())) << a->objectName().toStdString();
    names.insert(a->objectName());
    for (const QKeySequence& k : a->shortcuts()) {
      EXPECT_FALSE(keys.contains(k.toString())) << k.toString().toStdString();
      keys.insert(k.toString());
    }
  }
  EXPECT_GE(names.size(), 25);
}

TEST(MainWindow, GrabsEveryPaneAsANonBlankImage) {
  WindowFixture f;
  digihead::test::writeImageDrive(f.drive, 0, 30, cv::Size(160, 120));
  digihead::test::writeText(f.drive / "accel.csv", "frame,lateral\n0,0.1\n5,1.5\n10,-1\n20,0.4\n");
  MainWindow w(&f.settings);
  w.resize(1000, 760);
  w.show();
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  w.jobs()->waitForAll();
  w.showFrame(15);
  const QStringList files = w.grabPanes(qpath(f.tmp / "grabs"));
  ASSERT_EQ(files.size(), 7);
  for (const QString& file : files) {
    QImage img(file);
    ASSERT_FALSE(img.isNull()) << file.toStdString();
    EXPECT_GT(img.width(), 100);
    // Non-blank: more than a handful of distinct colours.
    QSet<QRgb> colours;
    for (int y = 0; y < img.height(); y += 3)
      for (int x = 0; x < img.width(); x += 3) colours.insert(img.pixel(x, y));
    // The timeline of a drive without annotations is a plain track; the panes show frames.
    EXPECT_GT(colours.size(), file.endsWith("timeline.png") ? 2 : 20) << file.toStdString();
  }
}

TEST(MainWindow, Figure_StepCostOnA1280x720JpegDrive) {
  // A measurement, not an assertion: a step decodes frames t and t−lag on the
  // GUI thread (cache misses) and refreshes every pane.
  WindowFixture f;
  digihead::test::writeImageDrive(f.drive, 0, 14, cv::Size(1280, 720), true, "jpg");
  MainWindow w(&f.settings);
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  QElapsedTimer t;
  auto walk = [&](const char* what, int pauseMs) {
    qint64 worst = 0, total = 0;
    for (int i = 1; i < 14; ++i) {
      t.start();
      w.showFrame(i);
      QApplication::processEvents();  // include the repaint
      const qint64 ns = t.nsecsElapsed();
      worst = std::max(worst, ns);
      total += ns;
      if (pauseMs) QTest::qWait(pauseMs);  // an annotator's pause: prefetch has time to run
    }
    std::printf("[ figure ] step on 1280x720 JPEG drive, %s: mean %.1f ms, worst %.1f ms\n", what, total / 13 / 1e6,
                worst / 1e6);
  };
  walk("no pause (decode on demand)", 0);
  w.showFrame(0);
  walk("frames cached", 0);
  EXPECT_EQ(w.currentFrame(), 13);
}

TEST(MainWindow, ADriveOpenInAnotherWorkbenchIsRefusedUntilItCloses) {
  WindowFixture f;
  digihead::test::writeImageDrive(f.drive, 0, 5, cv::Size(32, 24));
  {
    MainWindow first(&f.settings);
    ASSERT_TRUE(first.openDrive(qpath(f.drive), true));
    EXPECT_TRUE(std::filesystem::exists(f.drive / "drive.lock"));
    ASSERT_TRUE(first.openDrive(qpath(f.drive), true));  // reopening one's own drive is fine
    MainWindow second(&f.settings);
    EXPECT_FALSE(second.openDrive(qpath(f.drive), true));
    EXPECT_TRUE(second.lastError().contains("open in another workbench")) << second.lastError().toStdString();
    EXPECT_TRUE(second.lastError().contains(QString::number(QCoreApplication::applicationPid())));
    EXPECT_EQ(second.drive(), nullptr);
  }
  EXPECT_FALSE(std::filesystem::exists(f.drive / "drive.lock"));  // released with the window
  MainWindow third(&f.settings);
  EXPECT_TRUE(third.openDrive(qpath(f.drive), true));
}

TEST(MainWindow, HelpMenuShowsEveryShortcutOfTheRealActionsAndAbout) {
  WindowFixture f;
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  QMenu* help = nullptr;
  for (QAction* m : w.menuBar()->actions())
    if (m->menu() && QString(m->text()).remove('&') == "Help") help = m->menu();
  ASSERT_NE(help, nullptr);
  QStringList items;
  for (QAction* a : help->actions()) items << QString(a->text()).remove('&');
  EXPECT_TRUE(items.contains("Keyboard Shortcuts")) << items.join(", ").toStdString();
  EXPECT_TRUE(items.contains("About DigiHead Workbench")) << items.join(", ").toStdString();

  QTest::keyClick(&w, Qt::Key_F1);
  auto* sheet = w.findChild<QDialog*>("shortcutSheet");
  ASSERT_NE(sheet, nullptr);
  ASSERT_TRUE(QTest::qWaitFor([&] { return sheet->isVisible(); }, 2000));
  auto* table = sheet->findChild<QTableWidget*>("shortcutTable");
  ASSERT_NE(table, nullptr);
  std::map<QString, QString> keysOf;  // action → its keys, as the sheet lists them
  for (int r = 0; r < table->rowCount(); ++r) keysOf[table->item(r, 1)->text()] = table->item(r, 0)->text();
  int withKeys = 0;
  for (QAction* a : w.findChildren<QAction*>()) {
    if (a->shortcuts().isEmpty()) continue;
    ++withKeys;
    QStringList keys;
    for (const QKeySequence& k : a->shortcuts()) keys << k.toString(QKeySequence::NativeText);
    const QString name = QString(a->text()).remove('&');
    ASSERT_TRUE(keysOf.count(name)) << name.toStdString();
    EXPECT_EQ(keysOf[name], keys.join(", ")) << name.toStdString();
  }
  EXPECT_EQ(table->rowCount(), withKeys);
  EXPECT_EQ(keysOf["Keyboard Shortcuts"], QKeySequence(QKeySequence::HelpContents).toString(QKeySequence::NativeText));
}
