// digihead-cli evaluate-appearance: the appearance classifier beside the grid
// modes at equal completeness, on the sweep's own draws (docs/appearance.md).
#include <iostream>
#include <memory>
#include <stdexcept>

#include "eval/appearance_evaluation.h"
#include "appearance_forest_options.h"
#include "command_progress.h"
#include "commands.h"
#include "option_lists.h"
#include "drive/drive.h"
#include "pgrid/class_source.h"

namespace digihead::cli {

void addEvaluateAppearanceCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> train, test;
    std::string protocol = "honest", masks = "annotations", gold = "annotations", trainClasses = "klt", testClasses = "klt";
    std::string modes = "thesis,single,shrink", subsamples, levels = "0.4,0.5,0.6,0.7,0.8";
    int repeats = 3, block = 5;
    AppearanceForestOptions forest;
    std::string variants;
    double roiTop = 0.5;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("evaluate-appearance",
                                     "Accuracy at equal completeness of the appearance classifier beside the grid modes");
  cmd->add_option("--train", opt->train, "Drives whose painted masks train")->required();
  cmd->add_option("--test", opt->test, "Drives whose masks are scored")->required();
  cmd->add_option("--protocol", opt->protocol,
                  "honest (same drives; only frames not drawn for training are scored) or cross (other drives; all frames)")
      ->capture_default_str();
  cmd->add_option("--subsample", opt->subsamples, "Comma list of per-class training rates (default 0.2 honest, 1 cross)");
  cmd->add_option("--repeats", opt->repeats, "Draws per rate")->capture_default_str();
  cmd->add_option("--masks", opt->masks, "Masks that train: annotations (painted) or truth (every frame)")->capture_default_str();
  cmd->add_option("--gold", opt->gold, "Gold masks scored: annotations or truth")->capture_default_str();
  cmd->add_option("--train-classes", opt->trainClasses, "Class of a training frame without a hand dot")->capture_default_str();
  cmd->add_option("--test-classes", opt->testClasses, "Class of a test frame: a detector, annotations, truth, or a CSV")
      ->capture_default_str();
  cmd->add_option("--completeness", opt->levels, "Comma list of completeness levels for the table")->capture_default_str();
  cmd->add_option("--grid-mode", opt->modes, "Grid modes shown beside it")->capture_default_str();
  cmd->add_option("--block", opt->block, "Block (= grid cell) size in pixels")->capture_default_str();
  opt->forest.addTo(cmd);
  cmd->add_option("--variants", opt->variants,
                  "Ablation: comma list of classifier variants trained and scored on the same draws, each 'baseline' "
                  "(plain features, 50-tree forest) or FEATURES[:forest|boosted]");
  cmd->add_option("--roi-top", opt->roiTop, "Region of interest starts at this fraction of the height")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Draw and forest seed")->capture_default_str();
  cmd->add_flag("--json", opt->json, "JSON on stdout (schema in docs/appearance.md)");
  cmd->callback([opt] {
    if (opt->protocol != "honest" && opt->protocol != "cross") throw std::invalid_argument("--protocol must be honest or cross");
    const MaskSource masks = parseMaskSource(opt->masks), gold = parseMaskSource(opt->gold);
    const ClassSource trainClasses = parseClassSource(opt->trainClasses), testClasses = parseClassSource(opt->testClasses);
    if (opt->repeats < 1) throw std::invalid_argument("--repeats must be at least 1");
    AppearanceEvaluationOptions eo;
    SweepOptions& so = eo.sweep;
    so.cell = opt->block;
    so.roi.top = opt->roiTop;
    so.repeats = opt->repeats;
    so.seed = opt->seed;
    so.modes = gridModeList(opt->modes);
    so.completenessLevels = fractionList(opt->levels, "--completeness");
    so.subsamples =
        fractionList(opt->subsamples.empty() ? (opt->protocol == "honest" ? "0.2" : "1") : opt->subsamples, "--subsample");
    eo.appearance = opt->forest.appearance(opt->block, opt->seed);
    for (const std::string& v : splitList(opt->variants)) eo.variants.push_back({v, opt->forest.variant(v, opt->block, opt->seed)});
    // Drives exactly as `sweep` reads them.
    const CommandProgress progress(CommandProgress::Style::Bar);
    std::vector<SweepTrainDrive> train;
    for (const std::string& t : opt->train) {
      const Drive d = Drive::open(t);
      const std::filesystem::path folder = maskFolder(d, masks);
      const std::vector<int> frames = AnnotationStore(folder).maskFrames();
      train.push_back({d.dir(), folder, handDotShifts(d), loadShifts(d, trainClasses, frames, progress.stage("train classes"))});
    }
    std::vector<SweepTestDrive> test;
    for (const std::string& t : opt->test) {
      const Drive d = Drive::open(t);
      const std::filesystem::path from = maskFolder(d, masks);
      const std::vector<int> frames = AnnotationStore(from).maskFrames();
      test.push_back({d.dir(), from, maskFolder(d, gold), loadShifts(d, testClasses, frames, progress.stage("test classes")), {}});
    }
    const SweepData data = SweepData::load(train, test, so, progress.stage("masks"));
    if (opt->protocol == "honest" && !data.overlap())
      throw std::invalid_argument("--protocol honest needs test drives that share frames with the training drives");
    if (opt->protocol == "cross" && data.overlap())
      throw std::invalid_argument("--protocol cross needs test drives other than the training drives");
    const AppearanceEvaluation r = evaluateAppearance(data, train, test, eo, progress.stage("evaluate"));
    if (opt->json) {
      nlohmann::json j = r.toJson();
      j["train"] = opt->train;
      j["test"] = opt->test;
      j["masks"] = opt->masks;
      j["gold"] = opt->gold;
      if (!data.cameras().empty()) j["cameras"] = data.camerasJson();
      std::cout << j.dump(1) << "\n";
    } else {
      if (!data.cameras().empty()) std::cout << "cameras (the training drives' is the reference):\n" << data.camerasText() << "\n";
      std::cout << r.toText();
    }
  });
}

}  // namespace digihead::cli
