#include <gtest/gtest.h>

#include <QSignalSpy>

#include "actions/workbench_settings.h"
#include "test_support.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

TEST(WorkbenchSettings, DefaultsAreTheThesisValues) {
  digihead::test::TempDir tmp;
  WorkbenchSettings s(qpath(tmp / "s.ini"));
  const MovementClassifier::Options o = s.classBands();
  EXPECT_EQ(o.centreWidth, 20);
  EXPECT_EQ(o.sideWidth, 10);
  EXPECT_EQ(o.bandsPerSide, 6);
  EXPECT_EQ(s.brushSize(), 24);
  EXPECT_DOUBLE_EQ(s.overlayOpacity(), 0.45);
  EXPECT_EQ(s.cellSize(), 10);
  EXPECT_TRUE(s.recentDrives().isEmpty());
}

TEST(WorkbenchSettings, ValuesPersistAcrossInstancesAndSignalChanges) {
  digihead::test::TempDir tmp;
  {
    WorkbenchSettings s(qpath(tmp / "s.ini"));
    QSignalSpy spy(&s, &WorkbenchSettings::changed);
    s.setBrushSize(500);  // clamped
    s.setOverlayOpacity(0.8);
    s.setCellSize(16);
    MovementClassifier::Options o;
    o.centreWidth = 30;
    o.bandsPerSide = 4;
    s.setClassBands(o);
    s.setWindowGeometry("geo");
    EXPECT_EQ(spy.count(), 7);  // brush, opacity, cell, the three band values, geometry
    s.setBrushSize(200);        // same value: no signal
    EXPECT_EQ(spy.count(), 7);
  }
  WorkbenchSettings s(qpath(tmp / "s.ini"));
  EXPECT_EQ(s.brushSize(), WorkbenchSettings::kMaxBrushSize);
  EXPECT_DOUBLE_EQ(s.overlayOpacity(), 0.8);
  EXPECT_EQ(s.cellSize(), 16);
  EXPECT_EQ(s.classBands().centreWidth, 30);
  EXPECT_EQ(s.classBands().bandsPerSide, 4);
  EXPECT_EQ(s.windowGeometry(), QByteArray("geo"));
}

TEST(WorkbenchSettings, RecentDrivesAreMostRecentFirstWithoutDuplicates) {
  digihead::test::TempDir tmp;
  WorkbenchSettings s(qpath(tmp / "s.ini"));
  for (int i = 0; i < 10; ++i) s.addRecentDrive(QString("/data/d%1").arg(i));
  s.addRecentDrive("/data/d5/");
  const QStringList r = s.recentDrives();
  ASSERT_EQ(r.size(), WorkbenchSettings::kMaxRecentDrives);
  EXPECT_EQ(r.front(), "/data/d5");
  EXPECT_EQ(r.at(1), "/data/d9");
  EXPECT_EQ(r.count("/data/d5"), 1);
  s.removeRecentDrive("/data/d9");
  EXPECT_EQ(s.recentDrives().at(1), "/data/d8");
}

TEST(WorkbenchSettings, AHandEditedBadBandFallsBackToTheDefault) {
  digihead::test::TempDir tmp;
  digihead::test::writeText(tmp / "s.ini", "[movement]\nclassSideWidth=-3\n");
  WorkbenchSettings s(qpath(tmp / "s.ini"));
  EXPECT_EQ(s.classBands().sideWidth, 10);
}
