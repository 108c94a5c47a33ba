// train-accel: fit an accelerometer movement model (thesis 4.3–4.5, 4.7.2).
// evaluate-fusion: how much fusing the accelerometer into a visual detector
// helps on the frames vision flags.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "accel/accel_drive_methods.h"
#include "movement/calibrated_drive_movement.h"
#include "accel/accel_model.h"
#include "accel/accel_samples.h"
#include "commands.h"
#include "output_checks.h"
#include "drive/drive.h"
#include "movement/movement_evaluation.h"

namespace digihead::cli {

namespace {

std::string percent(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << 100 * v << "%";
  return s.str();
}

nlohmann::json scoreJson(const MovementScore& s) {
  return {{"frames", s.frames},           {"error_adjacent", s.errorAdjacent}, {"error_exact", s.errorExact},
          {"mae_px", s.maePx},            {"no_estimate", s.noEstimate}};
}

}  // namespace

void addTrainAccelCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> drives;
    std::string learner = "tree", out, gold = "auto";
    int smooth = 0, folds = 10;
    bool wide = false, contiguous = false, json = false;
    double ridge = 0;
    int treeDepth = 12, treeMinSamples = 4;
    unsigned long long seed = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "train-accel", "Train an accelerometer movement model (least squares or decision tree over the 74 TIDS features)");
  cmd->add_option("DRIVE", opt->drives, "Drive folders to train on (their gold movement dots are the labels)")->required();
  cmd->add_option("--learner", opt->learner, "lsq (least squares) or tree (decision tree)")
      ->check(CLI::IsMember({"lsq", "tree"}));
  cmd->add_option("--smooth", opt->smooth, "Local smoothing: mean of each sample and the N previous (thesis: 10; 0 = off)")
      ->check(CLI::Range(0, 1000));
  cmd->add_flag("--wide", opt->wide, "Add the wider features of section 4.5 (back 100/length 50, back 200/length 200, ...)");
  cmd->add_option("--ridge", opt->ridge, "Least squares ridge term (standardised features; 0 = plain least squares)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tree-depth", opt->treeDepth, "Decision tree maximum depth")->check(CLI::Range(1, 64));
  cmd->add_option("--tree-min-samples", opt->treeMinSamples, "Decision tree: smallest node that is split")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--gold", opt->gold, "Labels from annotations, truth, or auto (annotations if present, else truth)")
      ->check(CLI::IsMember(goldMovementSourceNames()));
  cmd->add_option("--folds", opt->folds, "Cross-validation folds (per drive)")->check(CLI::Range(2, 1000));
  cmd->add_option("--seed", opt->seed, "Cross-validation shuffle seed");
  cmd->add_flag("--contiguous-folds", opt->contiguous, "Folds are contiguous runs of frames instead of shuffled rows");
  cmd->add_option("--out", opt->out, "Model file to write (JSON, docs/formats.md)")->required();
  cmd->add_flag("--json", opt->json, "Machine-readable report on stdout");
  cmd->callback([opt] {
    refuseOutputsInDrives({opt->out}, opt->drives);
    AccelTrainingOptions t;
    t.learner = accelLearnerFromName(opt->learner);
    t.features.wide = opt->wide;
    t.features.smoothWindow = opt->smooth;
    t.leastSquares.ridge = opt->ridge;
    t.tree.maxDepth = opt->treeDepth;
    t.tree.minSampleCount = opt->treeMinSamples;
    CrossValidationOptions cv;
    cv.folds = opt->folds;
    cv.seed = opt->seed;
    cv.contiguous = opt->contiguous;
    const MovementClassifier classifier(t.classes);

    const GoldMovementSource gold = parseGoldMovementSource(opt->gold);
    std::vector<AccelSampleSet> sets;
    std::vector<std::vector<GoldMovement>> golds;
    for (const auto& dir : opt->drives) {
      const Drive drive = Drive::open(dir);
      const cv::Size size = drive.frameSize();
      const AccelFeatureStream stream = openAccelFeatureStream(drive, t.features);
      golds.push_back(loadGoldMovement(drive, gold, size));
      sets.push_back(buildAccelSamples(drive.name(), size.width, stream, golds.back()));
    }
    AccelModel model = AccelModel::train(sets, t);

    nlohmann::json drivesJson = nlohmann::json::array();
    std::size_t rows = 0;
    std::ostringstream text;
    text << "learner " << opt->learner << ", " << AccelFeatures(AccelFeatures::Options{opt->wide}).count()
         << " features, smoothing " << opt->smooth << ", " << opt->folds << "-fold CV per drive (seed " << opt->seed
         << (opt->contiguous ? ", contiguous" : ", shuffled") << ")\n";
    text << "error = class not equal or adjacent to the gold class (thesis 4.7); exact = class not equal\n";
    text << std::left << std::setw(28) << "drive" << std::right << std::setw(7) << "rows" << std::setw(12) << "train"
         << std::setw(12) << "train exact" << std::setw(12) << "CV" << std::setw(12) << "CV exact" << std::setw(12)
         << "pooled fit" << "\n";
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const AccelSampleSet& s = sets[i];
      rows += s.frames.size();
      // Per-drive figures, as Figure 29: trained on that drive alone.
      const AccelValidation v = validateAccel(s, t, cv);
      const MovementScore train = scoreMovement(golds[i], v.training, s.frameWidth, classifier);
      const MovementScore cross = scoreMovement(golds[i], v.crossValidated, s.frameWidth, classifier);
      // The saved model (all drives pooled) on this drive's rows.
      const MovementScore pooled = scoreMovement(golds[i], model.estimate(s), s.frameWidth, classifier);
      drivesJson.push_back({{"drive", s.drive},
                            {"rows", s.frames.size()},
                            {"gold_without_row", s.goldWithoutRow},
                            {"training", scoreJson(train)},
                            {"cross_validated", scoreJson(cross)},
                            {"pooled_model", scoreJson(pooled)}});
      text << std::left << std::setw(28) << s.drive << std::right << std::setw(7) << s.frames.size() << std::setw(12)
           << percent(train.errorAdjacent) << std::setw(12) << percent(train.errorExact) << std::setw(12)
           << percent(cross.errorAdjacent) << std::setw(12) << percent(cross.errorExact) << std::setw(12)
           << percent(pooled.errorAdjacent) << "\n";
      if (s.goldWithoutRow > 0)
        text << "  (" << s.goldWithoutRow << " gold frames too early for a feature row: scored as misses)\n";
    }
    model.setProvenance({{"drives", opt->drives}, {"rows", rows}, {"gold", opt->gold}, {"per_drive", drivesJson}});
    model.save(opt->out);
    if (opt->json) {
      std::cout << nlohmann::json{{"model", opt->out}, {"learner", opt->learner}, {"rows", rows}, {"drives", drivesJson}}.dump(2)
                << "\n";
    } else {
      std::cout << text.str() << "model written to " << opt->out << " (" << rows << " rows)\n";
    }
  });
}

void addEvaluateFusionCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> drives;
    std::string model, gold = "auto", visual = AccelMethodOptions{}.visualMethod;
    double minConfidence = AccelMethodOptions{}.fusion.minConfidence;
    double gateSigmas = AccelMethodOptions{}.fusion.gateSigmas;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate-fusion", "Fuse the accelerometer into a visual detector where vision flags a frame; score those frames");
  cmd->add_option("DRIVE", opt->drives, "Drive folders")->required();
  cmd->add_option("--model", opt->model, "Accelerometer model (train-accel); default: a tree cross-validated on each drive");
  cmd->add_option("--visual", opt->visual, "Visual method (a calibrated one on each drive's hand dots)")
      ->check(CLI::IsMember(visualMethodNames()))
      ->capture_default_str();
  cmd->add_option("--gold", opt->gold, "Gold standard: annotations, truth, or auto")
      ->check(CLI::IsMember(goldMovementSourceNames()));
  cmd->add_option("--min-confidence", opt->minConfidence, "Also flag visual estimates below this confidence (0: flags only)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--gate-sigmas", opt->gateSigmas,
                  "Keep a flagged visual estimate within this many accelerometer σ of the accelerometer's (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--json", opt->json, "Machine-readable output on stdout");
  cmd->callback([opt] {
    AccelMethodOptions o;
    if (!opt->model.empty()) o.model = AccelModel::load(opt->model);
    o.gold = parseGoldMovementSource(opt->gold);
    o.visualMethod = opt->visual;
    o.fusion.minConfidence = opt->minConfidence;
    o.fusion.gateSigmas = opt->gateSigmas;
    const MovementClassifier classifier;
    nlohmann::json rows = nlohmann::json::array();
    std::ostringstream text;
    text << std::left << std::setw(28) << "drive" << std::right << std::setw(8) << "gold" << std::setw(9) << "flagged"
         << std::setw(11) << "from accel" << std::setw(16) << "flagged: visual" << std::setw(9) << "fused" << std::setw(14)
         << "all: visual" << std::setw(9) << "fused" << "\n";
    for (const auto& dir : opt->drives) {
      const Drive drive = Drive::open(dir);
      const cv::Size size = drive.frameSize();
      const auto gold = loadGoldMovement(drive, o.gold, size);
      std::vector<int> frames;
      for (const auto& g : gold) frames.push_back(g.frame);
      const DriveFusion d = fuseDrive(drive, frames, o, JobControl{});
      const FlaggedFramesScore flagged = scoreFlaggedFrames(gold, d.fusion, d.visual, size.width, classifier);
      const MovementScore allVisual = scoreMovement(gold, d.visual, size.width, classifier);
      const MovementScore allFused = scoreMovement(gold, d.fusion.fused, size.width, classifier);
      rows.push_back({{"drive", drive.name()},
                      {"gold_frames", gold.size()},
                      {"flagged", d.fusion.flaggedFrames.size()},
                      {"from_accelerometer", d.fusion.fromAccelerometer},
                      {"kept_by_gate", d.fusion.keptByGate},
                      {"accel_sigma_px", d.accelSigmaPx},
                      {"flagged_visual", scoreJson(flagged.visual)},
                      {"flagged_fused", scoreJson(flagged.fused)},
                      {"all_visual", scoreJson(allVisual)},
                      {"all_fused", scoreJson(allFused)}});
      text << std::left << std::setw(28) << drive.name() << std::right << std::setw(8) << gold.size() << std::setw(9)
           << d.fusion.flaggedFrames.size() << std::setw(11) << d.fusion.fromAccelerometer << std::setw(16)
           << percent(flagged.visual.errorAdjacent) << std::setw(9) << percent(flagged.fused.errorAdjacent)
           << std::setw(14) << percent(allVisual.errorAdjacent) << std::setw(9) << percent(allFused.errorAdjacent) << "\n";
    }
    if (opt->json) std::cout << nlohmann::json{{"visual", opt->visual}, {"drives", rows}}.dump(2) << "\n";
    else std::cout << "error = class not equal or adjacent to the gold class; flagged = frames the visual detector flags\n"
                   << text.str();
  });
}

}  // namespace digihead::cli
