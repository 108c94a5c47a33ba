#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QUndoStack>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "commands/mask_stroke_command.h"
#include "views/crayon_canvas.h"
#include "views/overlay_colors.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::countValue;
using digihead::test::onlyLabels;

namespace {

constexpr int kW = 320, kH = 240;

// A canvas that shows a 320×240 frame at exactly one widget pixel per frame pixel.
struct CanvasFixture {
  CrayonCanvas canvas;
  QImage frame{kW, kH, QImage::Format_RGB32};
  CanvasFixture() {
    frame.fill(QColor(50, 50, 50));
    canvas.setFrame(frame, {});
    canvas.setFixedSize(kW, kH);
    canvas.show();
  }
  void stroke(std::initializer_list<QPoint> points) {
    auto it = points.begin();
    QTest::mousePress(&canvas, Qt::LeftButton, {}, *it);
    for (++it; it != points.end(); ++it) QTest::mouseMove(&canvas, *it);
    QTest::mouseRelease(&canvas, Qt::LeftButton, {}, *(points.end() - 1));
  }
};

// Reference footprint: pixel centres within brush/2 of the segment.
cv::Mat capsule(cv::Point2d a, cv::Point2d b, double diameter, cv::Size size) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  const double r2 = diameter * diameter / 4 + 1e-9;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const cv::Point2d d = b - a;
      const double len2 = d.dot(d);
      double t = len2 > 0 ? (cv::Point2d(x, y) - a).dot(d) / len2 : 0;
      t = std::clamp(t, 0.0, 1.0);
      const cv::Point2d e = a + t * d - cv::Point2d(x, y);
      if (e.dot(e) <= r2) m.at<uchar>(y, x) = 1;
    }
  return m;
}

}  // namespace

TEST(CrayonCanvas, StrokeSetsExactlyTheBrushFootprintAndUndoRestoresIt) {
  CanvasFixture f;
  // Something already painted, so undo must restore non-zero pixels too.
  f.canvas.setLabel(kUnsafe);
  f.canvas.setBrushSize(30);
  f.stroke({QPoint(100, 100)});
  const cv::Mat before = f.canvas.mask().clone();
  ASSERT_EQ(f.canvas.undoStack()->count(), 1);

  f.canvas.setLabel(kSafe);
  f.canvas.setBrushSize(9);
  f.stroke({QPoint(60, 100), QPoint(100, 110), QPoint(140, 100)});
  cv::Mat expected = before.clone();
  const cv::Mat a = capsule({60, 100}, {100, 110}, 9, {kW, kH});
  const cv::Mat b = capsule({100, 110}, {140, 100}, 9, {kW, kH});
  expected.setTo(1, a | b);
  EXPECT_EQ(cv::countNonZero(f.canvas.mask() != expected), 0);
  EXPECT_TRUE(onlyLabels(f.canvas.mask()));
  EXPECT_EQ(f.canvas.undoStack()->count(), 2);  // one step per stroke, not per pixel or event

  f.canvas.undoStack()->undo();
  EXPECT_EQ(cv::countNonZero(f.canvas.mask() != before), 0);
  f.canvas.undoStack()->redo();
  EXPECT_EQ(cv::countNonZero(f.canvas.mask() != expected), 0);
  f.canvas.undoStack()->undo();
  f.canvas.undoStack()->undo();
  EXPECT_EQ(cv::countNonZero(f.canvas.mask()), 0);
}

TEST(CrayonCanvas, TheUndoCommandStoresOnlyTheDirtyRectangle) {
  CanvasFixture f;
  f.canvas.setBrushSize(5);
  f.stroke({QPoint(10, 10), QPoint(30, 10)});
  const auto* cmd = dynamic_cast<const MaskStrokeCommand*>(f.canvas.undoStack()->command(0));
  ASSERT_NE(cmd, nullptr);
  EXPECT_EQ(cmd->rect(), QRect(QPoint(8, 8), QPoint(32, 12)));
  EXPECT_EQ(cmd->storedBytes(), 2u * 25 * 5);
  EXPECT_EQ(cmd->text().toStdString(), "Paint stroke");
}

TEST(CrayonCanvas, TwoMovesFarApartPaintOneContinuousLine) {
  CanvasFixture f;
  f.canvas.setBrushSize(3);
  f.stroke({QPoint(50, 120), QPoint(250, 120)});
  // Every column between the two positions is painted on the stroke's row: no holes.
  for (int x = 50; x <= 250; ++x) {
    ASSERT_EQ(f.canvas.mask().at<uchar>(120, x), kSafe) << "hole at x=" << x;
    ASSERT_EQ(f.canvas.mask().at<uchar>(119, x), kSafe);
    ASSERT_EQ(f.canvas.mask().at<uchar>(121, x), kSafe);
    ASSERT_EQ(f.canvas.mask().at<uchar>(122, x), kUnannotated);
  }
  // Diagonal too: the painted set is one 8-connected component.
  f.stroke({QPoint(20, 20), QPoint(220, 200)});
  cv::Mat labels;
  EXPECT_EQ(cv::connectedComponents(f.canvas.mask() == kSafe, labels, 8), 2);  // background + one stroke set
}

TEST(CrayonCanvas, EraserReturnsPixelsToZero) {
  CanvasFixture f;
  f.canvas.setBrushSize(40);
  f.canvas.setLabel(kUnsafe);
  f.stroke({QPoint(100, 100), QPoint(200, 100)});
  const int painted = countValue(f.canvas.mask(), kUnsafe);
  ASSERT_GT(painted, 3000);
  f.canvas.setLabel(kUnannotated);
  f.canvas.setBrushSize(60);
  f.stroke({QPoint(90, 100), QPoint(210, 100)});
  EXPECT_EQ(cv::countNonZero(f.canvas.mask()), 0);
  EXPECT_EQ(f.canvas.undoStack()->command(1)->text().toStdString(), "Erase");
}

TEST(CrayonCanvas, ClosedStrokeIsFilled) {
  CanvasFixture f;
  f.canvas.setBrushSize(3);
  f.canvas.setFillClosedStrokes(true);
  f.canvas.setLabel(kUnsafe);
  f.stroke({QPoint(100, 50), QPoint(200, 50), QPoint(200, 150), QPoint(100, 150), QPoint(100, 52)});
  EXPECT_EQ(f.canvas.mask().at<uchar>(100, 150), kUnsafe);
  EXPECT_EQ(f.canvas.mask().at<uchar>(51, 101), kUnsafe);
  EXPECT_EQ(f.canvas.mask().at<uchar>(160, 150), kUnannotated);
  EXPECT_TRUE(onlyLabels(f.canvas.mask()));
  EXPECT_EQ(f.canvas.undoStack()->count(), 1);
  f.canvas.undoStack()->undo();
  EXPECT_EQ(cv::countNonZero(f.canvas.mask()), 0);
}

TEST(CrayonCanvas, BrushSizeFollowsCtrlWheel) {
  CanvasFixture f;
  f.canvas.setBrushSize(16);
  QWheelEvent up(QPointF(50, 50), f.canvas.mapToGlobal(QPointF(50, 50)), {}, QPoint(0, 120), Qt::NoButton,
                 Qt::ControlModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&f.canvas, &up);
  EXPECT_EQ(f.canvas.brushSize(), 18);
  QWheelEvent down(QPointF(50, 50), f.canvas.mapToGlobal(QPointF(50, 50)), {}, QPoint(0, -240), Qt::NoButton,
                   Qt::ControlModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&f.canvas, &down);
  EXPECT_EQ(f.canvas.brushSize(), 14);
  EXPECT_DOUBLE_EQ(f.canvas.zoom(), 1.0);  // Ctrl+wheel resizes the brush, it does not zoom
}

TEST(CrayonCanvas, OverlayShowsLabelColoursKeepsOutlinesAndHides) {
  CanvasFixture f;
  f.canvas.setOverlayOpacity(1.0);
  f.canvas.setBrushSize(41);
  f.canvas.setLabel(kSafe);
  f.stroke({QPoint(80, 120)});
  f.canvas.setLabel(kUnsafe);
  f.stroke({QPoint(240, 120)});
  QTest::mouseMove(&f.canvas, QPoint(5, 5));  // keep the brush cursor away from the sampled pixels
  QImage img = f.canvas.grab().toImage();
  EXPECT_EQ(QColor(img.pixel(80, 120)), kSafeColor);
  EXPECT_EQ(QColor(img.pixel(240, 120)), kUnsafeColor);
  EXPECT_EQ(QColor(img.pixel(160, 120)), QColor(50, 50, 50));

  // Half opacity blends the fill with the frame; the outline stays opaque.
  f.canvas.setOverlayOpacity(0.5);
  img = f.canvas.grab().toImage();
  const QRgb half = img.pixel(80, 120);
  EXPECT_NEAR(qRed(half), (50 + kSafeColor.red()) / 2, 2);
  EXPECT_NEAR(qBlue(half), (50 + kSafeColor.blue()) / 2, 2);
  EXPECT_EQ(QColor(img.pixel(80, 100)), kSafeColor);  // top edge of the disc (radius 20.5)

  f.canvas.setOverlayOpacity(0.0);
  img = f.canvas.grab().toImage();
  EXPECT_EQ(QColor(img.pixel(80, 120)), QColor(50, 50, 50));
  EXPECT_EQ(QColor(img.pixel(80, 100)), kSafeColor);

  f.canvas.setOverlayVisible(false);
  img = f.canvas.grab().toImage();
  EXPECT_EQ(QColor(img.pixel(80, 100)), QColor(50, 50, 50));
  EXPECT_EQ(QColor(img.pixel(240, 120)), QColor(50, 50, 50));
}

TEST(CrayonCanvas, AStrokeRepaintsOnlyItsDirtyRectangle) {
  CanvasFixture f;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&f.canvas));
  ASSERT_TRUE(QTest::qWaitFor([&] { return !f.canvas.lastPaintRect().isEmpty(); }, 5000));  // the first, whole paint
  f.canvas.setBrushSize(5);
  f.stroke({QPoint(100, 100), QPoint(110, 100)});
  // The stroke's pending update() runs: the next paint is not the whole canvas (a full repaint never ends the wait).
  const QRect whole = f.canvas.rect();
  ASSERT_TRUE(QTest::qWaitFor([&] { return f.canvas.lastPaintRect() != whole; }, 5000)) << "only whole repaints";
  const QRect painted = f.canvas.lastPaintRect();
  EXPECT_FALSE(painted.isEmpty());
  EXPECT_LE(painted.width() * painted.height(), 40 * 30) << painted.width() << "x" << painted.height();
  EXPECT_TRUE(painted.contains(QPoint(105, 100)));
}

TEST(CrayonCanvas, Figure_StrokeCostAt1280x720) {
  // A measurement, not an assertion: what one mouse-move segment costs on a
  // full-size frame (rasterise + overlay refresh of the dirty rectangle).
  CrayonCanvas canvas;
  QImage frame(1280, 720, QImage::Format_RGB32);
  frame.fill(Qt::gray);
  canvas.setFrame(frame, {});
  canvas.resize(1280, 720);
  canvas.setBrushSize(24);
  QElapsedTimer t;
  t.start();
  constexpr int kSegments = 400;
  for (int i = 0; i < kSegments; ++i) {
    const double x = 100 + (i % 100) * 10.0;
    canvas.paintSegment({x, 200.0 + i}, {x + 10, 201.0 + i});
  }
  const double us = t.nsecsElapsed() / 1000.0 / kSegments;
  std::printf("[ figure ] crayon segment (10 px, brush 24, 1280x720): %.1f us\n", us);
  EXPECT_TRUE(onlyLabels(canvas.mask()));
}
