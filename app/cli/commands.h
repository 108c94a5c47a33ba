#pragma once

#include <CLI/CLI.hpp>

namespace digihead::cli {

// Each sub-command lives in its own command_<name>.cpp and registers itself
// here; the callback runs the command and throws on failure (main() turns
// exceptions into a message on stderr and a non-zero exit).
void addInfoCommand(CLI::App& app);
void addBuildGridsCommand(CLI::App& app);
void addAnnotateCommand(CLI::App& app);
void addSweepCommand(CLI::App& app);
void addEvaluateGridsCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);
void addCompareGridsCommand(CLI::App& app);
void addSynthCommand(CLI::App& app);
void addDetectCommand(CLI::App& app);
void addEvaluateMovementCommand(CLI::App& app);
void addTrainAccelCommand(CLI::App& app);
void addCalibrateMovementCommand(CLI::App& app);
void addEvaluateFusionCommand(CLI::App& app);
void addRecordCommand(CLI::App& app);
void addImportCommand(CLI::App& app);
void addTrainAppearanceCommand(CLI::App& app);
void addEvaluateAppearanceCommand(CLI::App& app);
void addExportCommand(CLI::App& app);
void addImportLabelsCommand(CLI::App& app);
void addEstimateHorizonCommand(CLI::App& app);
void addReviewCurveCommand(CLI::App& app);

}  // namespace digihead::cli
