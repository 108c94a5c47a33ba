#include <gtest/gtest.h>

#include <QTest>

#include "frame_view.h"
#include "main_window.h"
#include "test_support.h"

using namespace digihead;

TEST(MainWindow, OpensDriveAndStepsThroughFrames) {
  digihead::test::TempDir tmp;
  digihead::test::writeImageDrive(tmp.path(), 5, 30, cv::Size(64, 48));
  MainWindow w;
  w.resize(800, 600);
  w.show();
  ASSERT_TRUE(w.openDrive(QString::fromStdString(tmp.path().string()), true));
  EXPECT_EQ(w.currentFrame(), 5);
  QTest::keyClick(&w, Qt::Key_Right);
  EXPECT_EQ(w.currentFrame(), 6);
  QTest::keyClick(&w, Qt::Key_Right, Qt::ShiftModifier);
  EXPECT_EQ(w.currentFrame(), 16);
  QTest::keyClick(&w, Qt::Key_End);
  EXPECT_EQ(w.currentFrame(), 34);
  // The view shows the frame's own pixels: numberedFrame() encodes the frame number in the green channel.
  const QImage shown = w.frameView()->image();
  ASSERT_EQ(shown.size(), QSize(64, 48));
  EXPECT_EQ(qGreen(shown.pixel(10, 10)), 34);
  const QImage grabbed = w.frameView()->grab().toImage();
  EXPECT_FALSE(grabbed.isNull());
}

TEST(MainWindow, MalformedDriveShowsErrorInsteadOfCrashing) {
  digihead::test::TempDir tmp;
  digihead::test::writeText(tmp / "drive.json", "{ not json");
  MainWindow w;
  EXPECT_FALSE(w.openDrive(QString::fromStdString(tmp.path().string()), true));
  EXPECT_TRUE(w.lastError().contains("not valid JSON"));
  EXPECT_EQ(w.drive(), nullptr);
}
