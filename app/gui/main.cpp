// digihead: the workbench GUI. `digihead [DRIVE]`
#include <QApplication>
#include <QCommandLineParser>

#include "main_window.h"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName("DigiHead Workbench");
  QApplication::setOrganizationName("DigiHead");
  QCommandLineParser parser;
  parser.setApplicationDescription("Annotate driving video with safe and unsafe regions by demonstration");
  parser.addHelpOption();
  parser.addPositionalArgument("drive", "Drive folder to open");
  parser.process(app);

  digihead::MainWindow window;
  window.show();
  if (!parser.positionalArguments().isEmpty()) window.openDrive(parser.positionalArguments().first());
  return app.exec();
}
