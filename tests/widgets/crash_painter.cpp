// digihead_crash_painter: a workbench that paints without saving and is then
// killed by tests/widgets/crash_recovery_test.cpp (a real SIGKILL, so
// nothing of the process survives but what it wrote to disk).
//
//   digihead_crash_painter once DRIVE SETTINGS FRAME EXPECTED
//     Opens DRIVE in a MainWindow, paints three strokes on FRAME with real
//     mouse events (safe, unsafe, eraser; see kOnceStrokes), waits until the
//     crayon pane's recovery copy holds exactly the painted mask, writes that
//     mask to EXPECTED (what the test must get back), prints "ready" and
//     idles until killed.
//   digihead_crash_painter strokes DRIVE SETTINGS FRAME
//     With a bare CrayonPane on DRIVE's annotations (frame size kFrameWidth x
//     kFrameHeight) paints kStrokeRows full-width strokes on FRAME (stroke i along row
//     strokeRow(i), left to right in kMovesPerStroke moves, safe and unsafe
//     alternately) with a 1 ms recovery interval and the event loop running
//     between moves, so recovery copies are written all through the painting.
//     Prints "ready" before the first stroke, "stroke i" after each ("stroke
//     i parked" if a recovery copy exists by then), then "done", and idles
//     until killed.
//
// Synchronisation is only through these stdout lines (flushed at once).
// Exit codes: 2 usage, 3 the drive did not open, 4 no recovery copy appeared.
#include <QApplication>
#include <QElapsedTimer>
#include <QStandardPaths>
#include <QTest>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "crash_painter.h"
#include "actions/workbench_settings.h"
#include "drive/annotation_store.h"
#include "main_window.h"
#include "panes/crayon_pane.h"
#include "views/crayon_canvas.h"

using namespace digihead;

namespace {

void say(const std::string& line) {
  std::fputs((line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

/// The widget position whose image point (CrayonCanvas::imagePointOf) is `image`, to the nearest widget pixel.
QPoint widgetPointOf(const CrayonCanvas* c, QPointF image) {
  return (c->toWidget(image) - QPointF(0.5, 0.5)).toPoint();
}

/// One stroke by mouse: press at `a`, `moves` moves along the segment, release at `b` (image coordinates).
void mouseStroke(CrayonCanvas* c, QPointF a, QPointF b, int moves, bool runEvents) {
  QTest::mousePress(c, Qt::LeftButton, {}, widgetPointOf(c, a));
  for (int i = 1; i <= moves; ++i) {
    QTest::mouseMove(c, widgetPointOf(c, a + (b - a) * (static_cast<double>(i) / moves)));
    if (runEvents) QTest::qWait(1);  // lets the recovery timer fire mid-stroke too
  }
  QTest::mouseRelease(c, Qt::LeftButton, {}, widgetPointOf(c, b));
  if (runEvents) QTest::qWait(1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fputs("usage: digihead_crash_painter once|strokes DRIVE SETTINGS FRAME [EXPECTED]\n", stderr);
    return 2;
  }
  if (!std::getenv("QT_QPA_PLATFORM")) setenv("QT_QPA_PLATFORM", "offscreen", 1);
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  const std::string mode = argv[1];
  const QString drive = QString::fromLocal8Bit(argv[2]);
  const int frame = std::atoi(argv[4]);
  if ((mode != "once" || argc != 6) && (mode != "strokes" || argc != 5)) return 2;

  const std::filesystem::path annotations = std::filesystem::path(argv[2]) / "annotations";
  const AnnotationStore recovery(annotations / "recovery");
  WorkbenchSettings settings(QString::fromLocal8Bit(argv[3]));
  std::unique_ptr<MainWindow> window;
  std::unique_ptr<CrayonPane> bare;
  CrayonPane* pane = nullptr;
  if (mode == "once") {
    window = std::make_unique<MainWindow>(&settings);
    window->resize(900, 700);
    window->show();
    if (!window->openDrive(drive, true) || !window->waitForFrame()) return 3;
    window->showPane(MainWindow::kRegionsPane);
    window->showFrame(frame);
    if (!window->waitForFrame()) return 3;
    pane = window->crayonPane();
  } else {
    // Only the pane (what writes the recovery copies): starts in a fraction of a window's time.
    bare = std::make_unique<CrayonPane>();
    pane = bare.get();
    QImage image(crash_painter::kFrameWidth, crash_painter::kFrameHeight, QImage::Format_RGB32);
    image.fill(Qt::darkGray);
    pane->setStore(AnnotationStore(annotations), recovery, image.size());
    pane->setFrame(frame, image);
    pane->canvas()->setFixedSize(10 * image.width(), 10 * image.height());
    pane->show();
  }
  QApplication::processEvents();  // lay out the canvas before mapping points onto it
  CrayonCanvas* canvas = pane->canvas();
  if (pane->frame() != frame || canvas->mask().empty()) return 3;

  if (mode == "once") {
    for (const crash_painter::Stroke& s : crash_painter::kOnceStrokes) {
      canvas->setLabel(s.label);
      canvas->setBrushSize(s.brush);
      mouseStroke(canvas, s.from, s.to, 6, false);
    }
    const cv::Mat painted = canvas->mask().clone();
    pane->setRecoveryInterval(20);
    // Wait for the pane's own timer to park exactly this mask (rename is atomic: a present file is whole).
    QElapsedTimer waited;
    waited.start();
    for (;;) {
      QTest::qWait(5);
      try {
        if (std::filesystem::exists(recovery.maskPath(frame)) &&
            cv::countNonZero(recovery.readMask(frame, painted.size()) != painted) == 0)
          break;
      } catch (const std::exception&) {
      }
      if (waited.elapsed() > 20000) return 4;
    }
    writeRegionMask(argv[5], painted);
    say("ready");
  } else {
    pane->setRecoveryInterval(1);
    canvas->setBrushSize(crash_painter::kStrokeBrush);
    say("ready");
    for (int i = 0; i < crash_painter::kStrokeRows; ++i) {
      canvas->setLabel(crash_painter::strokeLabel(i));
      const double y = crash_painter::strokeRow(i);
      mouseStroke(canvas, {crash_painter::kStrokeFromX, y}, {crash_painter::kStrokeToX, y},
                  crash_painter::kMovesPerStroke, true);
      // "parked": a recovery copy exists now, so one must survive the kill.
      say("stroke " + std::to_string(i) + (std::filesystem::exists(recovery.maskPath(frame)) ? " parked" : ""));
    }
    say("done");
  }
  return app.exec();  // idle (timers keep running) until killed
}
