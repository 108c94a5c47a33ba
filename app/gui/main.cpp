// digihead: the workbench GUI.
//   digihead [DRIVE]                         open the workbench (on DRIVE)
//   digihead --grab-panes DIR [--frame N] [--grab-sources truth] DRIVE [DRIVE2]
//                                            save a PNG of each pane into DIR and exit
//                                            (runs headless with QT_QPA_PLATFORM=offscreen);
//                                            movement is detected, grids built and the
//                                            evaluation loaded first (DRIVE2: the second
//                                            drive of the grid comparison), so every pane has content
//            [--grab-annotate grid] [--grab-propagate N]
//                                            first run Review > Annotate Drive, or Edit > Propagate
//                                            from frame N's mask (both write into DRIVE: grab a copy)
#include <QApplication>
#include <QCommandLineParser>
#include <QStatusBar>
#include <QTextStream>
#include <QThread>
#include <QTimer>

#include <filesystem>
#include <vector>

#include "annotate/frame_annotator.h"
#include "common/error.h"
#include "common/image_allocator.h"
#include "common/opencv_threads.h"
#include "drive/output_guard.h"
#include "jobs/job_runner.h"
#include "main_window.h"
#include "panes/evaluate_pane.h"
#include "panes/grids_pane.h"

int main(int argc, char** argv) {
  digihead::tuneAllocatorForImages();
  digihead::keepOpenCvOnCallingThread();
  QApplication app(argc, argv);
  QApplication::setApplicationName("DigiHead Workbench");
  QApplication::setOrganizationName("DigiHead");
  QCommandLineParser parser;
  parser.setApplicationDescription("Annotate driving video with safe and unsafe regions by demonstration");
  parser.addHelpOption();
  parser.addPositionalArgument("drive", "Drive folder to open");
  const QCommandLineOption grab("grab-panes", "Save a screenshot of each pane into <dir> and exit.", "dir");
  const QCommandLineOption frame("frame", "Frame to show (with --grab-panes).", "n");
  const QCommandLineOption size("size", "Window size WxH for --grab-panes (default 1400x900).", "WxH", "1400x900");
  const QCommandLineOption sources("grab-sources",
                                   "Masks and classes the grids and the evaluation use for --grab-panes: annotations "
                                   "(hand) or truth (synthetic drives).",
                                   "annotations|truth", "annotations");
  // The review loop's screenshots show what its jobs wrote, so the grab can run them first.
  const QCommandLineOption annotate("grab-annotate",
                                    "With --grab-panes: run Review > Annotate Drive with this annotator first "
                                    "(writes DRIVE/auto: grab a copy of the drive).",
                                    "grid|classifier|combined");
  const QCommandLineOption propagate("grab-propagate",
                                     "With --grab-panes: carry the --frame's mask over the next <n> frames first "
                                     "(Edit > Propagate; writes their masks into DRIVE/annotations: grab a copy of the "
                                     "drive), then show the last of them on the Regions tab.",
                                     "n");
  parser.addOptions({grab, frame, size, sources, annotate, propagate});
  parser.process(app);
  const QStringList args = parser.positionalArguments();

  digihead::MainWindow window;
  if (parser.isSet(grab)) {
    QTextStream err(stderr);
    if (args.isEmpty()) {
      err << "error: --grab-panes needs a drive\n";
      return 1;
    }
    try {  // screenshots are computed output: never into a drive's annotations/ or truth/
      std::vector<std::filesystem::path> drives;
      for (const QString& d : args) drives.emplace_back(d.toStdString());
      digihead::checkOutputOutsideDrives(parser.value(grab).toStdString(), drives);
    } catch (const digihead::InputError& e) {
      err << "error: " << e.what() << "\n";
      return 1;
    }
    const QStringList wh = parser.value(size).split('x');
    window.resize(wh.value(0).toInt() > 0 ? wh.value(0).toInt() : 1400, wh.value(1).toInt() > 0 ? wh.value(1).toInt() : 900);
    window.show();
    if (!window.openDrive(args.first(), true)) {
      err << "error: " << window.lastError() << "\n";
      return 1;
    }
    window.jobs()->waitForAll();  // the accelerometer loads in the background
    // Fill every pane: detection (timeline strip, suggestions), grids, evaluation.
    digihead::SweepSources src;
    if (parser.value(sources) == "truth") {
      src.trainMasks = src.gold = digihead::MaskSource::Truth;
      src.trainClasses = src.testClasses = digihead::TruthDots{};
      src.testFrames = digihead::TestFrames::All;
    } else {
      src.trainClasses = src.testClasses = digihead::HandDots{};
    }
    window.session()->detectMovement();
    window.gridsPane()->setSources(src);
    window.gridsPane()->buildFromDrive(args.first());
    if (args.size() > 1) window.gridsPane()->buildFromDrive(args.at(1), true);
    window.evaluatePane()->setSources(src);
    window.evaluatePane()->load();
    window.jobs()->waitForAll();
    // The evaluation's first draws are summed on a thread of the pane's own.
    for (int i = 0; i < 500 && !window.evaluatePane()->isUpToDate(); ++i) {
      QApplication::processEvents(QEventLoop::AllEvents, 20);
      QThread::msleep(5);
    }
    if (parser.isSet(annotate)) {
      digihead::Annotator kind{};
      try {
        kind = digihead::annotatorFromName(parser.value(annotate).toStdString());
      } catch (const std::invalid_argument& e) {
        err << "error: --grab-annotate: " << e.what() << "\n";
        return 1;
      }
      if (window.annotateDrive(kind) == 0) {
        err << "error: --grab-annotate: " << window.statusBar()->currentMessage() << "\n";
        return 1;
      }
      window.jobs()->waitForAll();
    }
    int shown = parser.isSet(frame) ? parser.value(frame).toInt() : window.currentFrame();
    if (parser.isSet(propagate)) {
      bool ok = false;
      const int count = parser.value(propagate).toInt(&ok);
      if (!ok || count < 1) {
        err << "error: --grab-propagate: '" << parser.value(propagate) << "' is not a frame count of 1 or more\n";
        return 1;
      }
      window.showFrame(shown);
      window.waitForFrame();
      if (window.propagateMask(count) == 0) {
        err << "error: --grab-propagate: " << window.statusBar()->currentMessage() << "\n";
        return 1;
      }
      window.jobs()->waitForAll();
      QApplication::processEvents();  // the run's end: marks, status line
      shown += count;  // showFrame() keeps it within the drive
      window.showPane(digihead::MainWindow::kRegionsPane);
    }
    window.showFrame(shown);
    window.waitForFrame();
    QApplication::processEvents();
    const QStringList files = window.grabPanes(parser.value(grab));
    QTextStream out(stdout);
    for (const QString& f : files) out << f << "\n";
    return files.isEmpty() ? 1 : 0;
  }
  window.show();
  if (!args.isEmpty()) window.openDrive(args.first());
  return app.exec();
}
