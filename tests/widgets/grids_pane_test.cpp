#include <gtest/gtest.h>

#include <QLabel>
#include <QRegularExpression>
#include <QScrollArea>
#include <QScrollBar>
#include <QSpinBox>

#include "actions/workbench_settings.h"
#include "drive/annotation_store.h"
#include "jobs/job_runner.h"
#include "main_window.h"
#include "panes/grids_pane.h"
#include "pgrid/grid_comparison.h"
#include "test_support.h"
#include "views/frame_view.h"
#include "views/image_convert.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

constexpr int kW = 40, kH = 30;

/// Top half safe, bottom half unsafe; the left 8 columns unannotated.
cv::Mat halves() {
  cv::Mat m(kH, kW, CV_8UC1, cv::Scalar(1));
  m.rowRange(kH / 2, kH).setTo(2);
  m.colRange(0, 8).setTo(0);
  return m;
}

PGridSet centreSet(int frames) {
  PGridSet set;
  for (int i = 0; i < frames; ++i) set.add(0, halves());
  return set;
}

}  // namespace

TEST(GridsPane, ShowsEachClassGridInRedPurpleBlueWithItsFrameCount) {
  GridsPane pane;
  pane.resize(1100, 700);
  pane.show();
  PGridSet set = centreSet(3);
  cv::Mat leftMask(kH, kW, CV_8UC1, cv::Scalar(2));  // Left1: all unsafe
  set.add(-1, leftMask);
  pane.setGrids(set);
  pane.setCellSize(1);
  const QImage centre = pane.classImage(0);
  ASSERT_EQ(centre.size(), QSize(kW, kH));
  EXPECT_EQ(centre.pixel(20, 2), qRgb(0, 0, 255));   // safe: blue
  EXPECT_EQ(centre.pixel(20, 25), qRgb(255, 0, 0));  // unsafe: red
  EXPECT_EQ(centre.pixel(2, 2), qRgb(128, 0, 128));  // unannotated = 0.5: purple (BGR 255·v, 0, 255·(1 − v), rounded)
  EXPECT_EQ(pane.classImage(-1).pixel(20, 2), qRgb(255, 0, 0));
  EXPECT_EQ(pane.framesBehind(0), 3u);
  EXPECT_EQ(pane.framesBehind(-1), 1u);
  EXPECT_EQ(pane.classCaption(0), "Center · 3 frames");
  // A class without frames borrows the nearest one's grid (thesis mode) and says so.
  EXPECT_EQ(pane.classCaption(2), "Right2 · 0 frames\n(uses Center)");
  EXPECT_EQ(pane.classImage(2), centre);

  // The cell-size selector: 10-px cells average a cell's pixels (left two columns of a cell unannotated).
  QSpinBox* cell = pane.cellSpin();
  cell->setFocus();
  cell->selectAll();
  QTest::keyClicks(cell, "10");
  QTest::keyClick(cell, Qt::Key_Enter);
  EXPECT_EQ(pane.cellSize(), 10);
  const QImage coarse = pane.classImage(0);
  // Cell (0,0): 80 unannotated (0.5) + 20 safe (1) pixels → 0.6 → BGR (153, 0, 102).
  EXPECT_EQ(coarse.pixel(3, 3), qRgb(102, 0, 153));
  EXPECT_EQ(coarse.pixel(3, 3), coarse.pixel(9, 9));  // one colour per cell
  EXPECT_EQ(coarse.pixel(25, 2), qRgb(0, 0, 255));
}

TEST(GridsPane, OverlaysTheCurrentFramesClassGridOnTheFrame) {
  GridsPane pane;
  pane.show();
  pane.setGrids(centreSet(2));
  pane.setCellSize(1);
  pane.setOverlayOpacity(0.5);
  const QImage frame = toQImage(digihead::test::numberedFrame(4, cv::Size(kW, kH)));
  pane.setCurrentFrame(4, frame, std::nullopt);  // no estimate: the Center grid
  const QImage shown = pane.overlayView()->image();
  ASSERT_EQ(shown.size(), frame.size());
  const QRgb under = frame.pixel(20, 2);
  EXPECT_EQ(qBlue(shown.pixel(20, 2)), static_cast<int>(std::lround(0.5 * qBlue(under) + 0.5 * 255)));
  EXPECT_EQ(qRed(shown.pixel(20, 2)), static_cast<int>(std::lround(0.5 * qRed(under))));
  EXPECT_EQ(qRed(shown.pixel(20, 25)), static_cast<int>(std::lround(0.5 * qRed(frame.pixel(20, 25)) + 0.5 * 255)));
}

TEST(GridsPane, ComparesTwoDrivesGridsForAClass) {
  GridsPane pane;
  pane.show();
  pane.setGrids(centreSet(2));
  PGridSet other;
  cv::Mat m = halves();
  m.colRange(30, kW).setTo(2);  // the right part unsafe in B
  other.add(0, m);
  pane.setGrids(other, true);
  pane.setCellSize(1);
  pane.setComparisonClass(0);
  pane.setComparisonThreshold(0.9);
  ASSERT_TRUE(pane.comparison().has_value());
  const GridComparison expected = compareGrids(*pane.grids(), *pane.comparisonGrids(), 0, 1, 0.9);
  EXPECT_DOUBLE_EQ(pane.comparison()->differ, expected.differ);
  EXPECT_DOUBLE_EQ(pane.comparison()->conflict, expected.conflict);
  const QImage img = pane.comparisonView()->image();
  EXPECT_EQ(img.pixel(20, 2), qRgb(150, 150, 200));  // safe in both: grey-blue
  EXPECT_EQ(img.pixel(35, 2), qRgb(255, 0, 255));    // safe in A, unsafe in B: purple
  EXPECT_EQ(img.pixel(20, 25), qRgb(40, 40, 40));    // unsafe in both
}

TEST(GridsPane, BuildsTheGridsFromADriveInABackgroundJob) {
  digihead::test::TempDir tmp;
  const auto drive = tmp / "drive";
  digihead::test::writeImageDrive(drive, 0, 20, cv::Size(kW, kH));
  AnnotationStore store(drive / "annotations");
  MovementDots dots;
  for (int f : {2, 5, 9}) {
    store.writeMask(f, halves());
    dots.set({f, 19.5, 10, {}});
  }
  store.writeMovement(dots);
  JobRunner jobs;
  GridsPane pane;
  pane.setJobRunner(&jobs);
  SweepSources src;
  src.trainClasses = HandDots{};
  pane.setSources(src);
  ASSERT_GT(pane.buildFromDrive(qpath(drive)), 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return pane.grids().has_value(); }, 10000));
  EXPECT_EQ(pane.framesBehind(0), 3u);
  pane.setCellSize(1);
  EXPECT_EQ(pane.classImage(0).pixel(20, 2), qRgb(0, 0, 255));
}

// The helper that looked at the workbench under Xvfb at 1024×700 found the
// fourth column of thumbnails cut at the splitter and the comparison legend
// drawn under the comparison view.
TEST(GridsPane, At1024x700TheThumbnailsFitTheirColumnAndTheLegendIsNotCovered) {
  digihead::test::TempDir tmp;
  WorkbenchSettings settings(qpath(tmp / "s.ini"));
  MainWindow w(&settings);
  ASSERT_TRUE(digihead::test::showAt(w, QSize(1024, 700), MainWindow::kGridsPane));
  w.gridsPane()->setGrids(centreSet(2));
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.gridsPane()->findChildren<QLabel*>(QRegularExpression("^gridsThumb")).isEmpty(); }, 10000));
  digihead::test::settleLayouts();  // the pane's layouts settle once it is shown
  ASSERT_EQ(w.size(), QSize(1024, 700));
  // Every thumbnail whole inside the scroll area's width: no sideways scrolling.
  auto* scroll = w.gridsPane()->findChild<QScrollArea*>("gridsThumbScroll");
  ASSERT_NE(scroll, nullptr);
  const QList<QLabel*> thumbs = w.gridsPane()->findChildren<QLabel*>(QRegularExpression("^gridsThumb"));
  EXPECT_EQ(thumbs.size(), 13);
  for (QLabel* t : thumbs) {
    const QRect r(t->mapTo(scroll->viewport(), QPoint(0, 0)), t->size());
    EXPECT_LE(r.right(), scroll->viewport()->width()) << t->objectName().toStdString();
  }
  EXPECT_EQ(scroll->horizontalScrollBar()->maximum(), 0);
  // The legend below the comparison view, not under it, and tall enough for its lines.
  auto* view = w.gridsPane()->findChild<QWidget*>("gridsCompare");
  auto* legend = w.gridsPane()->findChild<QLabel*>("gridsCompareInfo");
  ASSERT_NE(view, nullptr);
  ASSERT_NE(legend, nullptr);
  const QRect v(view->mapTo(&w, QPoint(0, 0)), view->size());
  const QRect l(legend->mapTo(&w, QPoint(0, 0)), legend->size());
  EXPECT_FALSE(v.intersects(l)) << "view " << v.y() << "+" << v.height() << ", legend " << l.y();
  EXPECT_GE(legend->height(), legend->heightForWidth(legend->width()));
  EXPECT_EQ(legend->visibleRegion().boundingRect(), legend->rect());
}
