// digihead-cli compare-grids: where two grid sets disagree (thesis Figures 53-54).
#include <stdexcept>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "output_checks.h"
#include "drive/atomic_file.h"
#include "eval/region_evaluation.h"
#include "pgrid/grid_comparison.h"
#include "pgrid/pgrid_set.h"

namespace digihead::cli {

void addCompareGridsCommand(CLI::App& app) {
  struct Options {
    std::string a, b, cls = "Center", out;
    int cell = 5;
    double threshold = 0.9, roiTop = 0.5;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("compare-grids", "Show and measure where two grid sets classify a class differently");
  cmd->add_option("A", opt->a, "First grid set (.pgrids from build-grids)")->required();
  cmd->add_option("B", opt->b, "Second grid set")->required();
  cmd->add_option("--class", opt->cls, "Movement class (Left6 ... Center ... Right6)")->capture_default_str();
  cmd->add_option("--cell", opt->cell, "Cell size in pixels")->capture_default_str();
  cmd->add_option("--threshold", opt->threshold, "Threshold T")->capture_default_str();
  cmd->add_option("--roi-top", opt->roiTop, "The measured region starts at this fraction of the height")->capture_default_str();
  cmd->add_option("--out", opt->out, "Image to write (PNG)")->required();
  cmd->add_flag("--json", opt->json, "Result as JSON on stdout");
  cmd->callback([opt] {
    if (!(opt->threshold >= 0.5 && opt->threshold < 1)) throw std::invalid_argument("--threshold must be in [0.5, 1)");
    if (opt->cell < 1 || opt->cell > 255) throw std::invalid_argument("--cell must be 1 to 255");
    if (!(opt->roiTop >= 0 && opt->roiTop < 1)) throw std::invalid_argument("--roi-top must be in [0, 1)");
    refuseOutputsInDrives({opt->out}, {});  // reads no drive: only the drive --out may lie in
    const PGridSet a = PGridSet::load(opt->a), b = PGridSet::load(opt->b);
    const MovementClass c = a.classifier().fromName(opt->cls);
    RegionOfInterest roi;
    roi.top = opt->roiTop;
    const GridComparison cmp = compareGrids(a, b, c, opt->cell, opt->threshold, roi);
    const double differ = cmp.differ, conflict = cmp.conflict;
    const cv::Mat& img = cmp.image;
    std::vector<unsigned char> png;
    cv::imencode(".png", img, png);
    writeFileAtomically(opt->out, png);
    const nlohmann::json j{{"class", opt->cls}, {"threshold", opt->threshold}, {"cell", opt->cell},
                           {"differ", differ}, {"conflict", conflict}, {"out", opt->out}};
    if (opt->json) std::cout << j.dump(2) << "\n";
    else
      std::cout << "class " << opt->cls << ": " << 100 * differ << "% of the lower half classified differently ("
                << 100 * conflict << "% safe in one, unsafe in the other) -> " << opt->out << "\n";
  });
}

}  // namespace digihead::cli
