// calibrate-movement: fit a visual detector's rotation and parallax gains to
// hand movement dots, for klt-cal / thesis-cal on other drives.
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "command_progress.h"
#include "commands.h"
#include "output_checks.h"
#include "drive/drive.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/movement_detector.h"

namespace digihead::cli {

void addCalibrateMovementCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> drives;
    std::string method = "klt", out;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate-movement", "Fit a visual detector's rotation and parallax gains to the drives' hand movement dots");
  cmd->add_option("DRIVE", opt->drives, "Drive folders whose annotations/movement.csv are the labels")->required();
  cmd->add_option("--method", opt->method, "Visual detector to calibrate")->check(CLI::IsMember(movementDetectorNames()));
  cmd->add_option("--out", opt->out, "Calibration file to write (JSON, docs/formats.md)")->required();
  cmd->add_flag("--json", opt->json, "Machine-readable report on stdout");
  cmd->callback([opt] {
    refuseOutputsInDrives({opt->out}, opt->drives);
    const CommandProgress progress(CommandProgress::Style::Bar);
    std::vector<Drive> drives;
    for (const auto& d : opt->drives) drives.push_back(Drive::open(d));
    const JobControl job = progress.stage("detect");
    const MovementCalibration c = fitMovementCalibration(drives, opt->method, CalibratedMethodOptions{}, job);
    c.save(opt->out);
    if (opt->json) {
      std::cout << nlohmann::json{{"out", opt->out}, {"calibration", c.toJson()}}.dump(2) << "\n";
    } else {
      std::printf("%s: rotation gain %.4f, parallax gain %.4f, from %zu hand dots; written to %s\n", opt->method.c_str(),
                  c.rotationGain(), c.parallaxGain(), c.dots(), opt->out.c_str());
    }
  });
}

}  // namespace digihead::cli
