// digihead-cli estimate-horizon: where each drive's camera sees the horizon
// (docs/appearance.md, "Across cameras").
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command_progress.h"
#include "commands.h"
#include "drive/drive.h"
#include "movement/horizon_estimation.h"

namespace digihead::cli {

void addEstimateHorizonCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> drives;
    HorizonEstimateOptions estimate;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "estimate-horizon", "Horizon row and centre column of each drive's camera (focus of expansion of KLT tracks, or drive.json)");
  cmd->add_option("DRIVE", opt->drives, "Drives")->required();
  cmd->add_option("--pairs", opt->estimate.pairs, "Frame pairs sampled over the drive")->capture_default_str();
  cmd->add_option("--lag", opt->estimate.lag, "Frames between the two of a pair (0: the drive's movement lag)")->capture_default_str();
  cmd->add_flag("--json", opt->json, "One JSON object per drive on stdout");
  cmd->callback([opt] {
    if (opt->estimate.pairs < 3) throw std::invalid_argument("--pairs must be at least 3");
    if (opt->estimate.lag < 0) throw std::invalid_argument("--lag must be 0 (the drive's) or more");
    const CommandProgress progress(CommandProgress::styleFor(opt->json, false));
    for (const std::string& path : opt->drives) {
      const Drive d = Drive::open(path);
      const int lag = opt->estimate.lag > 0 ? opt->estimate.lag : d.movementLag();
      HorizonEstimate e;
      const CameraGeometry g = driveCameraGeometry(d, opt->estimate, progress.stage("horizon of " + d.name()), &e);
      nlohmann::json j = g.toJson();
      j["drive"] = path;
      const auto orNull = [](bool found, double v) { return found ? nlohmann::json(v) : nlohmann::json(nullptr); };
      j["estimate"] = {{"found", e.found},
                       {"method", e.found ? nlohmann::json(e.method) : nlohmann::json(nullptr)},
                       {"horizon_row", orNull(e.found, e.horizonRow)},
                       {"centre_column", orNull(e.found, e.centreColumn)},
                       {"row_spread", orNull(e.found, e.rowSpread)},
                       {"pairs_tried", e.pairsTried},
                       {"pairs_used", e.pairsUsed},
                       {"lag", lag},
                       {"tracks_row", orNull(e.tracksFound, e.tracksRow)},
                       {"tracks_spread", orNull(e.tracksFound, e.tracksSpread)},
                       {"segments_row", orNull(e.segmentsFound, e.segmentsRow)},
                       {"segments_spread", orNull(e.segmentsFound, e.segmentsSpread)}};
      const auto rowText = [](bool found, double row, double spread) {
        if (!found) return std::string("none");
        std::ostringstream o;
        o << std::fixed << std::setprecision(1) << row << " ± " << spread;
        return o.str();
      };
      if (opt->json) {
        std::cout << j.dump() << "\n";
        continue;
      }
      std::cout << std::fixed << std::setprecision(1) << path << ": " << g.frame.width << "x" << g.frame.height << ", horizon row "
                << g.horizonRow << ", centre column " << g.centreColumn << " (" << horizonSourceName(g.source) << ")";
      if (e.found)
        std::cout << "; estimate " << e.horizonRow << ", " << e.centreColumn << " by " << e.method << " (row spread " << e.rowSpread
                  << " px, " << e.pairsUsed << " of " << e.pairsTried << " pairs, lag " << lag << "; tracks "
                  << rowText(e.tracksFound, e.tracksRow, e.tracksSpread) << ", segments "
                  << rowText(e.segmentsFound, e.segmentsRow, e.segmentsSpread) << ")";
      else if (!d.horizonRow())
        std::cout << "; no estimate (" << e.pairsTried << " pairs tried)";
      std::cout << "\n";
    }
  });
}

}  // namespace digihead::cli
