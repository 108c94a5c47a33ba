// digihead-cli evaluate-grids: the comparison of thesis Figure 55 — several
// train → test pairs at a few (sub-sample, threshold) points, accuracy with
// completeness beside it.
#include <iostream>
#include <memory>

#include "command_progress.h"
#include "commands.h"
#include "option_lists.h"
#include "drive/drive.h"
#include "eval/results_table.h"
#include "eval/sweep_drives.h"
#include "pgrid/pgrid_set.h"

namespace digihead::cli {

namespace {

// ".7/.98,.7/.9" → {{0.7, 0.98}, {0.7, 0.9}}
std::vector<OperatingPoint> parsePoints(const std::string& text) {
  std::vector<OperatingPoint> out;
  for (const std::string& item : splitList(text, ',')) {
    const auto parts = splitList(item, '/');
    try {
      if (parts.size() != 2) throw std::invalid_argument("");
      std::size_t n1 = 0, n2 = 0;
      OperatingPoint p{std::stod(parts[0], &n1), std::stod(parts[1], &n2)};
      if (n1 != parts[0].size() || n2 != parts[1].size()) throw std::invalid_argument("");
      out.push_back(p);
    } catch (const std::exception&) {
      throw std::invalid_argument("--points item '" + item + "' is not SUBSAMPLE/THRESHOLD (e.g. .7/.98)");
    }
    if (!(out.back().subsample > 0 && out.back().subsample <= 1))
      throw std::invalid_argument("--points item '" + item + "': the sub-sample rate must be in (0, 1]");
    if (!(out.back().threshold >= 0.5 && out.back().threshold < 1))
      throw std::invalid_argument("--points item '" + item + "': the threshold must be in [0.5, 1)");
  }
  if (out.empty()) throw std::invalid_argument("--points is empty");
  return out;
}

}  // namespace

void addEvaluateGridsCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> tests;
    std::string points = ".7/.98,.7/.9,.4/.98", modes = "shrink", gold = "annotations", testClasses = "klt",
                trainClasses = "klt";
    int repeats = 5, cell = 5;
    double roiTop = 0.5;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate-grids", "Accuracy (completeness) of train -> test pairs at a few sub-sample/threshold points (thesis Figure 55)");
  cmd->add_option("--test", opt->tests,
                  "TRAIN[+TRAIN...]:TEST, one per row group; the same drive on both sides gives thesis and honest rows")
      ->required();
  cmd->add_option("--points", opt->points, "Columns SUBSAMPLE/THRESHOLD, comma-separated")->capture_default_str();
  cmd->add_option("--grid-mode", opt->modes, "Comma list of thesis, single, shrink (a row each)")->capture_default_str();
  cmd->add_option("--gold", opt->gold, "Gold masks: annotations (hand) or truth")->capture_default_str();
  cmd->add_option("--test-classes", opt->testClasses, "Class of a test frame: a detector, annotations, truth or a CSV")
      ->capture_default_str();
  cmd->add_option("--train-classes", opt->trainClasses, "Class of a training frame without a hand dot")->capture_default_str();
  cmd->add_option("--repeats", opt->repeats, "Sub-sample draws averaged per point")->capture_default_str();
  cmd->add_option("--cell", opt->cell, "Cell size in pixels (1-255)")->capture_default_str();
  cmd->add_option("--roi-top", opt->roiTop, "Region of interest starts at this fraction of the height")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Sub-sample seed")->capture_default_str();
  cmd->add_flag("--json", opt->json, "The table as JSON on stdout (schema in docs/pgrid.md)");
  cmd->callback([opt] {
    ResultsTableOptions ro;
    ro.points = parsePoints(opt->points);
    ro.sweep.cell = opt->cell;
    ro.sweep.roi.top = opt->roiTop;
    ro.sweep.repeats = opt->repeats;
    ro.sweep.seed = opt->seed;
    ro.sweep.modes = gridModeList(opt->modes);
    SweepSources sources;
    sources.gold = parseMaskSource(opt->gold);
    sources.testClasses = parseClassSource(opt->testClasses);
    sources.trainClasses = parseClassSource(opt->trainClasses);
    const CommandProgress progress(CommandProgress::Style::Bar);
    std::vector<ResultsTest> tests;
    for (const std::string& spec : opt->tests) {
      const auto sides = splitList(spec, ':');
      if (sides.size() != 2 || sides[0].empty() || sides[1].empty())
        throw std::invalid_argument("--test '" + spec + "' is not TRAIN[+TRAIN...]:TEST");
      ResultsTest t;
      std::string trainNames;
      for (const std::string& path : splitList(sides[0], '+')) {
        const Drive d = Drive::open(path);
        t.train.push_back(sweepTrainDrive(d, sources, progress.stage("train classes")));
        trainNames += (trainNames.empty() ? "" : "+") + d.name();
      }
      const Drive testDrive = Drive::open(sides[1]);
      t.test.push_back(sweepTestDrive(testDrive, sources, progress.stage("test classes")));
      t.label = trainNames == testDrive.name() ? trainNames : trainNames + " - " + testDrive.name();
      tests.push_back(std::move(t));
    }
    const ResultsTable table = buildResultsTable(tests, ro, progress.stage("table"));
    if (opt->json) {
      nlohmann::json j = table.toJson();
      j["gold"] = opt->gold;
      j["test_classes"] = opt->testClasses;
      j["cell"] = opt->cell;
      j["repeats"] = opt->repeats;
      std::cout << j.dump(1) << "\n";
    } else {
      std::cout << "gold: " << (opt->gold == "truth" ? "exact truth" : "hand annotations") << "; test frames classed by "
                << opt->testClasses << "; " << opt->repeats << " draws per point\n"
                << table.toText();
    }
  });
}

}  // namespace digihead::cli
