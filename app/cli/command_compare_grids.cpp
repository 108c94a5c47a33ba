// digihead-cli compare-grids: where two grid sets disagree (thesis Figures 53-54).
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "drive/atomic_file.h"
#include "eval/region_evaluation.h"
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
    const PGridSet a = PGridSet::load(opt->a), b = PGridSet::load(opt->b);
    if (a.size() != b.size()) throw std::invalid_argument("the grid sets differ in size");
    const MovementClass c = a.classifier().fromName(opt->cls);
    const CellLayout layout{a.size(), opt->cell};
    const ThresholdRule rule(opt->threshold);
    const cv::Mat la = expandCells(classifyCells(a.effectiveCells(c, opt->cell), layout, rule, GridWeights{}), layout);
    const cv::Mat lb = expandCells(classifyCells(b.effectiveCells(c, opt->cell), layout, rule, GridWeights{}), layout);
    // Colours after Figure 53: A's safe area blue, B's aqua, both grey-blue;
    // purple where one says safe and the other unsafe (classified differently).
    cv::Mat img(a.size(), CV_8UC3, cv::Scalar(40, 40, 40));
    img.setTo(cv::Scalar(255, 0, 0), (la == 1) & (lb != 1));
    img.setTo(cv::Scalar(255, 255, 0), (lb == 1) & (la != 1));
    img.setTo(cv::Scalar(200, 150, 150), (la == 1) & (lb == 1));
    img.setTo(cv::Scalar(255, 0, 255), ((la == 1) & (lb == 2)) | ((la == 2) & (lb == 1)));
    RegionOfInterest roi;
    roi.top = opt->roiTop;
    const cv::Rect r = roi.rect(a.size());
    const cv::Mat ra = la(r), rb = lb(r);
    const double differ = static_cast<double>(cv::countNonZero(ra != rb)) / static_cast<double>(r.area());
    const double conflict = static_cast<double>(cv::countNonZero(((ra == 1) & (rb == 2)) | ((ra == 2) & (rb == 1)))) /
                            static_cast<double>(r.area());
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
