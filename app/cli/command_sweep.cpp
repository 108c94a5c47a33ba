// digihead-cli sweep: the threshold × sub-sample evaluation of thesis 5.3.2,
// with repeats, the honest protocol and grid modes compared at equal completeness.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "eval/appearance_sweep.h"
#include "appearance_forest_options.h"
#include "command_progress.h"
#include "commands.h"
#include "option_lists.h"
#include "output_checks.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "eval/sweep.h"
#include "eval/sweep_drives.h"
#include "pgrid/class_source.h"

namespace digihead::cli {

namespace {

// "a:b:step" (inclusive, by integer steps so 0.98 stays 0.98) or "x,y,z".
std::vector<double> parseList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  try {
    if (text.find(':') != std::string::npos) {
      double a, b, s;
      char c1, c2;
      std::istringstream in(text);
      if (!(in >> a >> c1 >> b >> c2 >> s) || c1 != ':' || c2 != ':' || s <= 0 || b < a) throw std::invalid_argument("");
      const long n = std::lround((b - a) / s);
      for (long i = 0; i <= n; ++i) out.push_back(std::round((a + static_cast<double>(i) * s) * 1e6) / 1e6);
    } else {
      for (const std::string& item : splitList(text)) out.push_back(std::stod(item));
    }
  } catch (const std::exception&) {
    throw std::invalid_argument(what + " '" + text + "' is not a list (x,y,z) or a range (from:to:step)");
  }
  if (out.empty()) throw std::invalid_argument(what + " is empty");
  return out;
}

}  // namespace

void addSweepCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> train, test;
    std::string thresholds = "0.5:0.98:0.02", subsamples = "0.05,0.1,0.2,0.3,0.4,0.5,0.6,0.7", modes = "thesis,single,shrink";
    std::string gold = "annotations", trainMasks = "annotations", testFrames = "annotated", testClasses = "klt", trainClasses = "klt", csv, plot;
    std::string annotator = "grid", model;
    int repeats = 5, cell = 5;
    AppearanceForestOptions forest;
    double roiTop = 0.5;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sweep", "Accuracy and completeness over thresholds x sub-sample rates (thesis 5.3.2)");
  cmd->add_option("--train", opt->train, "Drives whose hand annotations build the grids")->required();
  cmd->add_option("--test", opt->test, "Drives whose hand-annotated frames are scored")->required();
  cmd->add_option("--thresholds", opt->thresholds, "from:to:step or a list")->capture_default_str();
  cmd->add_option("--subsample", opt->subsamples, "Sub-sample rates, list or range")->capture_default_str();
  cmd->add_option("--repeats", opt->repeats, "Random draws per rate")->capture_default_str();
  cmd->add_option("--cell", opt->cell, "Cell size in pixels (1-255)")->capture_default_str();
  cmd->add_option("--grid-mode", opt->modes, "Comma list of thesis, single, shrink")->capture_default_str();
  cmd->add_option("--gold", opt->gold, "Gold masks: annotations (hand) or truth")->capture_default_str();
  cmd->add_option("--test-classes", opt->testClasses,
                  "Class of a test frame: a detector (klt, thesis), annotations (gold dots), truth, or a CSV")
      ->capture_default_str();
  cmd->add_option("--train-classes", opt->trainClasses, "Class of a training frame without a hand dot")->capture_default_str();
  cmd->add_option("--train-masks", opt->trainMasks, "Masks that build the grids: annotations (hand) or truth (every frame)")
      ->capture_default_str();
  cmd->add_option("--test-frames", opt->testFrames, "Frames scored: annotated (hand-annotated ones) or all (every gold mask)")
      ->capture_default_str();
  cmd->add_option("--roi-top", opt->roiTop, "Region of interest starts at this fraction of the height")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Sub-sample seed")->capture_default_str();
  cmd->add_option("--annotator", opt->annotator,
                  "grid (the --grid-mode grids only), or classifier and/or combined (comma list): the appearance "
                  "classifier scored beside the grids, trained per draw on the drawn --train frames' painted masks "
                  "and scored only on frames it was not trained on")
      ->capture_default_str();
  cmd->add_option("--model", opt->model,
                  "With --annotator classifier|combined: score this model (train-appearance) at every point instead of "
                  "training per draw. Honesty is then yours: it must not have been trained on the --test frames");
  opt->forest.addTo(cmd, "Per-draw classifier: ");
  cmd->add_flag("--json", opt->json, "JSON on stdout (schema in docs/pgrid.md)");
  cmd->add_option("--csv", opt->csv, "Write the points as CSV");
  cmd->add_option("--plot", opt->plot, "Write accuracy/completeness plots (PNG)");
  cmd->callback([opt, cmd] {
    // Annotators first: a wrong combination is reported before any drive is read.
    AppearanceSweepOptions ap;
    for (const std::string& a : splitList(opt->annotator)) {
      const Annotator an = annotatorFromName(a);
      if (an != Annotator::Grid) ap.annotators.push_back(an);
    }
    const bool trainingOptions = AppearanceForestOptions::given(cmd);
    if (ap.annotators.empty() && !opt->model.empty()) throw std::invalid_argument("--model needs --annotator classifier or combined");
    if (ap.annotators.empty() && trainingOptions)
      throw std::invalid_argument("--trees, --depth, --cap and --no-prior need --annotator classifier or combined");
    if (!opt->model.empty() && trainingOptions)
      throw std::invalid_argument("--trees, --depth, --cap and --no-prior shape the per-draw models; a --model file is used as it is");
    std::optional<AppearanceModel> model;
    if (!opt->model.empty()) {
      model = AppearanceModel::load(opt->model);
      if (model->block() != opt->cell)
        throw std::invalid_argument("--model has " + std::to_string(model->block()) + " px blocks but --cell is " + std::to_string(opt->cell));
      ap.model = &*model;
    }
    ap.appearance = opt->forest.appearance(opt->cell, opt->seed);
    SweepOptions so;
    so.cell = opt->cell;
    so.roi.top = opt->roiTop;
    so.thresholds = parseList(opt->thresholds, "--thresholds");
    so.subsamples = parseList(opt->subsamples, "--subsample");
    so.repeats = opt->repeats;
    so.seed = opt->seed;
    so.modes = gridModeList(opt->modes);
    SweepSources sources;
    sources.trainMasks = parseMaskSource(opt->trainMasks);
    sources.trainClasses = parseClassSource(opt->trainClasses);
    sources.gold = parseMaskSource(opt->gold);
    sources.testFrames = parseTestFrames(opt->testFrames);
    sources.testClasses = parseClassSource(opt->testClasses);
    std::vector<std::string> readDrives = opt->train;
    readDrives.insert(readDrives.end(), opt->test.begin(), opt->test.end());
    refuseOutputsInDrives({opt->csv, opt->plot}, readDrives);
    const CommandProgress progress(CommandProgress::Style::Bar);  // stdout holds the one result
    std::vector<SweepTrainDrive> train;
    for (const std::string& t : opt->train) train.push_back(sweepTrainDrive(Drive::open(t), sources, progress.stage("train classes")));
    std::vector<SweepTestDrive> test;
    for (const std::string& t : opt->test) test.push_back(sweepTestDrive(Drive::open(t), sources, progress.stage("test classes")));
    const auto t0 = std::chrono::steady_clock::now();
    const SweepData data = SweepData::load(train, test, so, progress.stage("masks"));
    const double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const SweepResult r = ap.annotators.empty() ? runSweep(data, so, progress.stage("sweep"))
                                                : runAppearanceSweep(data, train, test, so, ap, progress.stage("sweep"));
    const std::size_t points = so.subsamples.size() * static_cast<std::size_t>(so.repeats) * so.modes.size();
    if (!opt->csv.empty()) writeFileAtomically(opt->csv, r.toCsv());
    if (!opt->plot.empty()) {
      std::vector<unsigned char> png;
      cv::imencode(".png", plotSweep(r), png);
      writeFileAtomically(opt->plot, png);
    }
    if (opt->json) {
      nlohmann::json j = r.toJson();
      j["load_seconds"] = loadSeconds;
      j["cell"] = so.cell;
      j["gold"] = opt->gold;
      j["test_classes"] = opt->testClasses;
      j["train_without_class"] = data.trainWithoutClass;
      j["test_without_class"] = data.testWithoutClass;
      if (!data.cameras().empty()) j["cameras"] = data.camerasJson();
      if (!ap.annotators.empty()) {
        std::vector<std::string> names;
        for (Annotator a : ap.annotators) names.push_back(annotatorName(a));
        j["annotators"] = names;
        j["model"] = opt->model.empty() ? nlohmann::json(nullptr) : nlohmann::json(opt->model);
      }
      std::cout << j.dump(1) << "\n";
    } else {
      if (!data.cameras().empty()) std::cout << "cameras (the training drives' is the reference):\n" << data.camerasText() << "\n";
      std::cout << r.toText();
      std::cout << "\nprecompute " << loadSeconds << " s; sweep " << r.seconds << " s for " << points
                << " (mode, rate, draw) builds x " << so.thresholds.size() << " thresholds ("
                << 1000 * r.seconds / static_cast<double>(std::max<std::size_t>(1, points)) << " ms per build, all thresholds and the curve included)\n";
    }
  });
}

}  // namespace digihead::cli
