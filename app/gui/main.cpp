// digihead: the workbench GUI.
//   digihead [DRIVE]                         open the workbench (on DRIVE)
//   digihead --grab-panes DIR [--frame N] DRIVE
//                                            save a PNG of each pane into DIR and exit
//                                            (runs headless with QT_QPA_PLATFORM=offscreen)
#include <QApplication>
#include <QCommandLineParser>
#include <QTextStream>
#include <QTimer>

#include "job_runner.h"
#include "main_window.h"

int main(int argc, char** argv) {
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
  parser.addOptions({grab, frame, size});
  parser.process(app);
  const QStringList args = parser.positionalArguments();

  digihead::MainWindow window;
  if (parser.isSet(grab)) {
    QTextStream err(stderr);
    if (args.isEmpty()) {
      err << "error: --grab-panes needs a drive\n";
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
    if (parser.isSet(frame)) window.showFrame(parser.value(frame).toInt());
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
