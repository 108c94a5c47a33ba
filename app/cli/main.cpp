// digihead-cli: the batch driver of digihead_core. One sub-command per stage.
#include <iostream>

#include "commands.h"
#include "common/error.h"
#include "common/image_allocator.h"
#include "common/opencv_threads.h"
#include "common/progress.h"

int main(int argc, char** argv) {
  digihead::tuneAllocatorForImages();
  digihead::keepOpenCvOnCallingThread();
  CLI::App app{"DigiHead Workbench batch tool: annotate driving video by demonstration"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "digihead-cli 0.1.0");
  digihead::cli::addInfoCommand(app);
  digihead::cli::addBuildGridsCommand(app);
  digihead::cli::addAnnotateCommand(app);
  digihead::cli::addSweepCommand(app);
  digihead::cli::addEvaluateGridsCommand(app);
  digihead::cli::addBenchCommand(app);
  digihead::cli::addCompareGridsCommand(app);
  digihead::cli::addSynthCommand(app);
  digihead::cli::addDetectCommand(app);
  digihead::cli::addEvaluateMovementCommand(app);
  digihead::cli::addTrainAccelCommand(app);
  digihead::cli::addCalibrateMovementCommand(app);
  digihead::cli::addEvaluateFusionCommand(app);
  digihead::cli::addRecordCommand(app);
  digihead::cli::addImportCommand(app);
  digihead::cli::addTrainAppearanceCommand(app);
  digihead::cli::addEvaluateAppearanceCommand(app);
  digihead::cli::addExportCommand(app);
  digihead::cli::addImportLabelsCommand(app);
  digihead::cli::addEstimateHorizonCommand(app);
  digihead::cli::addReviewCurveCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const digihead::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const digihead::OutputError& e) {
    std::cerr << "error: cannot write " << e.what() << "\n";
    return 1;
  } catch (const digihead::JobCancelled&) {
    std::cerr << "cancelled\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
