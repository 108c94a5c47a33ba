#include <algorithm>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "accel/accel_drive_methods.h"
#include "command_progress.h"
#include "commands.h"
#include "common/error.h"
#include "drive/drive.h"
#include "movement/movement_evaluation.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/movement_detector.h"

namespace digihead::cli {

namespace {

// The estimates of `method` on the gold frames of `drive`. The one place a
// method name becomes estimates: accelerometer and fused methods join here.
std::vector<MovementEstimate> estimatesFor(const Drive& drive, const std::string& method, const std::vector<int>& frames,
                                           const AccelMethodOptions& accel, const CalibratedMethodOptions& calibrated,
                                           const JobControl& job) {
  if (isAccelMethod(method)) return accelMethodEstimates(drive, method, frames, accel, job);
  const auto visual = visualMethodNames();
  if (std::find(visual.begin(), visual.end(), method) != visual.end())
    return visualMethodEstimates(drive, method, frames, calibrated, job);
  std::string known;
  for (const auto& names : {visual, accelMethodNames()})
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown movement method '" + method + "' (known: " + known + ")");
}

}  // namespace

void addEvaluateMovementCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> drives;
    std::vector<std::string> methods{"thesis", "klt"};
    std::string gold = "auto";
    std::string model, calibration;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate-movement", "Score movement methods against the gold standard (thesis 4.7, Figures 29 and 31)");
  cmd->add_option("DRIVE", opt->drives, "Drive folders")->required();
  cmd->add_option("--method", opt->methods, "Methods (columns), e.g. --method thesis klt");
  cmd->add_option("--gold", opt->gold, "Gold standard: annotations, truth, or auto (annotations if present, else truth)")
      ->check(CLI::IsMember(goldMovementSourceNames()));
  cmd->add_flag("--json", opt->json, "Machine-readable output on stdout (schema in docs/movement.md)");
  cmd->add_option("--model", opt->model,
                  "Accelerometer model (train-accel) for accel-lsq/accel-tree/fused; without it they are cross-validated "
                  "per drive (docs/accelerometer.md)");
  cmd->add_option("--calibration", opt->calibration,
                  "Movement calibration (calibrate-movement) for klt-cal/thesis-cal; without it they are calibrated on "
                  "each drive's hand movement dots, cross-validated (docs/movement.md)");
  cmd->callback([opt] {
    const CommandProgress progress(CommandProgress::Style::Bar);  // stdout holds the one result
    std::vector<DriveMethodEstimates> drives;
    const GoldMovementSource gold = parseGoldMovementSource(opt->gold);
    AccelMethodOptions accel = accelMethodOptions(opt->model, gold);
    CalibratedMethodOptions calibrated;
    if (!opt->calibration.empty()) calibrated.calibration = MovementCalibration::load(opt->calibration);
    accel.visualCalibration = calibrated.calibration;  // fused starts from klt-cal
    for (const auto& dir : opt->drives) {
      const Drive drive = Drive::open(dir);
      DriveMethodEstimates d = driveMovementGold(drive, gold);
      std::vector<int> frames;
      for (const auto& g : d.gold) frames.push_back(g.frame);
      for (const auto& m : opt->methods) d.byMethod[m] = estimatesFor(drive, m, frames, accel, calibrated, progress.stage(m + " on " + drive.name()));
      drives.push_back(std::move(d));
    }
    const MovementEvaluation ev = evaluateMovement(drives, opt->methods);
    if (opt->json) std::cout << ev.toJson().dump(2) << "\n";
    else std::cout << ev.toText();
  });
}

}  // namespace digihead::cli
