#include <iostream>
#include <memory>

#include "commands.h"
#include "drive/drive.h"
#include "drive/drive_summary.h"

namespace digihead::cli {

void addInfoCommand(CLI::App& app) {
  struct Options {
    std::string drive;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("info", "Summarise a drive: frames, size, accelerometer coverage, annotations");
  cmd->add_option("DRIVE", opt->drive, "Drive folder")->required();
  cmd->add_flag("--json", opt->json, "Machine-readable output on stdout");
  cmd->callback([opt] {
    const Drive drive = Drive::open(opt->drive);
    const DriveSummary s = summariseDrive(drive);
    if (opt->json) std::cout << s.toJson().dump(2) << "\n";
    else std::cout << s.toText();
  });
}

}  // namespace digihead::cli
