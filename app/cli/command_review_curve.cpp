// digihead-cli review-curve: the annotation loop simulated with a drive's gold
// masks as the annotator, in the workbench's doubt order beside sequential and
// random orders (docs/workbench.md, "review-curve").
#include <iostream>
#include <memory>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "appearance_forest_options.h"
#include "command_progress.h"
#include "commands.h"
#include "drive/annotation_store.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "eval/review_curve.h"
#include "option_lists.h"
#include "output_checks.h"
#include "pgrid/class_source.h"

namespace digihead::cli {
void addReviewCurveCommand(CLI::App& app) {
  struct Options {
    std::string drive, gold = "annotations", classes = "klt", annotator = "classifier", orders = "doubt,sequential";
    std::string levels = "0.5,0.6,0.7,0.8", reach = "0.97,0.98,0.99,0.995,0.999", gridMode = "shrink", plot;
    std::string regionDoubt = "unsure", firstFrame = "middle";
    int maxHand = 30, every = 1, cell = 5;
    double targetAccuracy = 0.97, targetCompleteness = 0.7, threshold = 0.9, roiTop = 0.5;
    AppearanceForestOptions forest;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "review-curve", "Simulate the annotation loop with the drive's gold masks as the annotator: accuracy against hand frames");
  cmd->add_option("drive", opt->drive, "Drive folder")->required();
  cmd->add_option("--gold", opt->gold, "Gold masks the simulated annotator paints: annotations or truth")->capture_default_str();
  cmd->add_option("--classes", opt->classes, "Class of a frame without a hand dot: a detector, truth, or a CSV")
      ->capture_default_str();
  cmd->add_option("--annotator", opt->annotator, "classifier, combined or grid")->capture_default_str();
  cmd->add_option("--order", opt->orders, "Comma list of orders: doubt, sequential, random")->capture_default_str();
  cmd->add_option("--region-doubt", opt->regionDoubt,
                  "The doubt order's region doubt: unsure (share of unsure pixels, as the workbench) or expected-error")
      ->capture_default_str();
  cmd->add_option("--max-hand", opt->maxHand, "Steps: 1 … this many hand frames")->capture_default_str();
  cmd->add_option("--first", opt->firstFrame,
                  "The doubt order's first frame: middle (of the pool) or representative (the appearance medoid)")
      ->capture_default_str();
  cmd->add_option("--every", opt->every, "The frames an order may paint: every k-th frame with a gold mask (all are scored)")
      ->capture_default_str();
  cmd->add_option("--target-accuracy", opt->targetAccuracy, "The accuracy an order must reach …")->capture_default_str();
  cmd->add_option("--target-completeness", opt->targetCompleteness, "… at this completeness (over all frames)")
      ->capture_default_str();
  cmd->add_option("--completeness", opt->levels, "Comma list of completeness levels reported")->capture_default_str();
  cmd->add_option("--reach", opt->reach, "Comma list of accuracies (at the target completeness) whose hand frames are reported")
      ->capture_default_str();
  cmd->add_option("--threshold", opt->threshold, "Threshold of the fixed-threshold accuracy and completeness")->capture_default_str();
  cmd->add_option("--cell", opt->cell, "Cell (= classifier block) size in pixels")->capture_default_str();
  cmd->add_option("--grid-mode", opt->gridMode, "Grid mode of --annotator grid")->capture_default_str();
  opt->forest.addTo(cmd);
  cmd->add_option("--roi-top", opt->roiTop, "Region of interest starts at this fraction of the height")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Forest seed and the random order's shuffle")->capture_default_str();
  cmd->add_option("--plot", opt->plot, "Write the curves as a PNG plot");
  cmd->add_flag("--json", opt->json, "JSON on stdout (schema in docs/workbench.md)");
  cmd->callback([opt] {
    refuseOutputsInDrives({opt->plot}, {opt->drive});
    const MaskSource gold = parseMaskSource(opt->gold);
    const ClassSource classes = parseClassSource(opt->classes);
    SweepOptions so;
    so.cell = opt->cell;
    so.roi.top = opt->roiTop;
    ReviewCurveOptions ro;
    ro.annotator = annotatorFromName(opt->annotator);
    ro.orders.clear();
    for (const std::string& o : splitList(opt->orders)) ro.orders.push_back(parseReviewOrderKind(o));
    if (ro.orders.empty()) throw std::invalid_argument("--order needs at least one order");
    ro.completenessLevels = fractionList(opt->levels, "--completeness");
    ro.reachLevels = fractionList(opt->reach, "--reach");
    ro.regionDoubt = parseRegionDoubt(opt->regionDoubt);
    ro.firstFrame = parseFirstFrame(opt->firstFrame);
    ro.maxHandFrames = opt->maxHand;
    ro.every = opt->every;
    ro.targetAccuracy = opt->targetAccuracy;
    ro.targetCompleteness = opt->targetCompleteness;
    ro.threshold = opt->threshold;
    ro.gridMode = gridModeFromName(opt->gridMode);
    ro.appearance = opt->forest.appearance(opt->cell, opt->seed);
    ro.seed = opt->seed;
    (void)ThresholdRule(ro.threshold);  // a bad threshold fails before the masks are read

    const CommandProgress progress(CommandProgress::Style::Bar);
    const Drive d = Drive::open(opt->drive);
    const std::filesystem::path folder = maskFolder(d, gold);
    const std::vector<int> frames = AnnotationStore(folder).maskFrames();
    if (frames.empty()) throw InputError((folder / "regions").string(), "", "no gold mask to simulate the annotator with");
    FrameShifts shifts = loadShifts(d, classes, frames, progress.stage("classes"));
    const FrameShifts dots = handDotShifts(d);
    // A frame without a dot or an estimate is annotated as Center, as
    // `annotate` and the workbench annotate it: it stays in the drive scored.
    std::size_t centred = 0;
    for (int f : frames)
      if (!dots.count(f) && shifts.emplace(f, 0.0).second) ++centred;
    const std::vector<SweepTrainDrive> train{{d.dir(), folder, dots, shifts}};
    const std::vector<SweepTestDrive> test{{d.dir(), folder, folder, dots, shifts}};
    const SweepData data = SweepData::load(train, test, so, progress.stage("masks"));
    const ReviewCurves r = runReviewCurves(data, train, test, so, ro, progress.stage("review"));
    if (!opt->plot.empty()) {
      std::vector<unsigned char> png;
      cv::imencode(".png", plotReviewCurves(r), png);
      writeFileAtomically(opt->plot, png);
    }
    if (opt->json) {
      nlohmann::json j = r.toJson();
      j["drive"] = opt->drive;
      j["gold"] = opt->gold;
      j["classes"] = opt->classes;
      j["frames_without_class"] = centred;
      std::cout << j.dump(1) << "\n";
    } else {
      if (centred > 0) std::cout << centred << " frames without a movement estimate: annotated as Center\n";
      std::cout << r.toText();
    }
  });
}

}  // namespace digihead::cli
