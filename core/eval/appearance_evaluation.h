#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "annotate/frame_annotator.h"
#include "appearance/appearance_annotation.h"
#include "appearance/appearance_model.h"
#include "appearance/appearance_training.h"
#include "common/progress.h"
#include "eval/sweep.h"

namespace digihead {

struct AppearanceEvaluationOptions {
  /// Draws, region of interest, class bands, grid modes and completeness
  /// levels, exactly as the grid sweep uses them (its thresholds are ignored).
  SweepOptions sweep;
  AppearanceOptions appearance;
  /// Ablation: when not empty, each variant is trained and scored on every
  /// draw instead of `appearance` (same frames, same scoring), its rows named
  /// "classifier:NAME" and "combined:NAME".
  struct Variant {
    std::string name;
    AppearanceOptions appearance;
  };
  std::vector<Variant> variants;
};

/// One row of the equal-completeness table: an annotator (a grid mode, or
/// "classifier" / "combined") at one sub-sample rate.
struct AppearanceEvaluationRow {
  std::string annotator;
  double subsample = 0;
  std::vector<SweepStat> accuracy;  ///< per completeness level, mean ± std over repeats
};

struct AppearanceEvaluation {
  std::string protocol;  ///< "honest" (train and test drives share frames; held-out frames scored) or "cross"
  std::vector<double> levels;
  std::vector<AppearanceEvaluationRow> rows;
  std::size_t trainFrames = 0, testFrames = 0;
  double meanTrainSeconds = 0;      ///< per model: features + forest
  double meanForestSeconds = 0;     ///< per model: the forest alone
  double meanSamples = 0;           ///< training samples kept per model
  double predictFramesPerSecond = 0;  ///< test frames decoded + predicted per second (all workers)
  /// Per variant (empty without variants): the same three timings and its feature count.
  struct VariantCost {
    std::string name;
    int features = 0;
    double meanTrainSeconds = 0, meanLearnerSeconds = 0, predictFramesPerSecond = 0;
  };
  std::vector<VariantCost> variantCosts;
  double seconds = 0;

  nlohmann::json toJson() const;
  std::string toText() const;
};

/// Scores the appearance classifier beside the grid modes at equal
/// completeness, on exactly the sweep's draws: for each sub-sample rate and
/// repeat, the per-class draw runSweep() makes (same seed) picks the
/// training frames; the model is trained on their painted masks only and
/// scored on the test frames — in the honest protocol only those not drawn
/// (a test frame never trains the model that scores it). Grid figures are
/// runSweep()'s equal-completeness points of the same draws (honest
/// protocol when the drives overlap, else all test frames).
/// Accuracy–completeness curves are built as SweepEvaluator::curve() does, over
/// the ROI blocks (block = sweep cell size) with gold pixels.
/// @throws std::invalid_argument if options.sweep.cell differs from options.appearance.block,
///         InputError for bad frames or masks, JobCancelled
AppearanceEvaluation evaluateAppearance(const SweepData& data, const std::vector<SweepTrainDrive>& train,
                                        const std::vector<SweepTestDrive>& test, const AppearanceEvaluationOptions& options,
                                        const JobControl& job = {});

/// The model of one sweep draw: trained (trainAppearance, streaming from the
/// drives) on exactly the painted masks of the drawn training frames `chosen`
/// (indices into data.trainFrames(), classes as drawn), with the forest and
/// sample seed options.forest.seed + repeat — what evaluateAppearance() and
/// the classifier points of runAppearanceSweep() both score.
/// @throws std::invalid_argument without both safe and unsafe painted blocks, InputError, JobCancelled
AppearanceModel trainSweepDrawModel(const SweepData& data, const std::vector<SweepTrainDrive>& train,
                                    const std::vector<std::size_t>& chosen, const AppearanceOptions& options, int repeat,
                                    const MovementClassifier::Options& classes, const JobControl& job = {},
                                    AppearanceTrainingStats* stats = nullptr);

/// The test frames (indices into data.testFrames(), ascending) a model trained
/// on the draw `chosen` may be scored on: those that are not one of the drawn
/// training frames (every test frame when the drives do not overlap).
std::vector<std::size_t> heldOutTestFrames(const SweepData& data, const std::vector<std::size_t>& chosen);

/// One ROI block of one scored frame: the annotator's confidence and the gold
/// (12 bytes: a block has at most 64 × 64 pixels, so the counts fit 16 bits).
struct AppearanceBlockScore {
  std::int32_t confidence = 0;  ///< P(safe) rounded to millionths, as classifyConfidence() rounds it
  std::uint16_t safe = 0, unsafe = 0;  ///< gold pixels of the block inside the ROI
  std::uint16_t silent = 0;            ///< ROI pixels of the block without a gold label
};

/// Block scores of one (already trained) model on chosen test frames: what
/// the accuracy–completeness curves and the threshold tallies are read from.
/// Memory: 24 bytes per ROI block and scored frame (both annotators), e.g.
/// 6,144 blocks of a 640×480 lower half: 150 kB a frame.
struct AppearanceScores {
  std::vector<std::size_t> testFrames;  ///< indices into data.testFrames()
  /// Per entry of testFrames: its ROI blocks with gold or silent pixels.
  std::vector<std::vector<AppearanceBlockScore>> classifier, combined;
  double seconds = 0;  ///< decode + features + forest (all workers)

  /// The curve built as SweepEvaluator::curve() builds the grids' (blocks with
  /// gold pixels, sorted by max(c, 1 − c), labelled safe iff c ≥ 0.5), over the
  /// entries `frames` of testFrames (positions; all when null).
  AccuracyCurve curve(Annotator annotator, const std::vector<std::size_t>* frames = nullptr) const;
  /// Pixel tallies at a threshold as SweepEvaluator::evaluate() makes them: a
  /// block is classified by ThresholdRule on its confidence (≥ T safe, ≤ 1 − T
  /// unsafe, else unsure); silent pixels of classified blocks are silentAnnotated.
  SweepTally tally(Annotator annotator, const ThresholdRule& rule, const std::vector<std::size_t>* frames = nullptr) const;
};

/// Scores `model` on chosen test frames of `data` (indices into
/// data.testFrames(); frames decoded from test[frame.drive], gold from its
/// gold folder; in parallel, one frame per worker). The combined annotator is
/// the mean of the classifier's confidence and the model's class prior (the
/// classifier alone without one). The caller is responsible for honesty: the
/// model must not have been trained on these frames (see heldOutTestFrames()).
/// @throws InputError for bad frames or masks, std::invalid_argument for a size mismatch, JobCancelled
AppearanceScores scoreAppearanceBlocks(const AppearanceModel& model, const SweepData& data,
                                       const std::vector<SweepTestDrive>& test, const std::vector<std::size_t>& testFrames,
                                       const RegionOfInterest& roi, const JobControl& job = {});

/// Curves of scoreAppearanceModel().
struct AppearanceCurves {
  AccuracyCurve classifier, combined;
  std::size_t frames = 0;
  double seconds = 0;
};

/// The classifier's and the combined annotator's accuracy–completeness curves
/// of scoreAppearanceBlocks() on chosen test frames (same honesty caveat).
AppearanceCurves scoreAppearanceModel(const AppearanceModel& model, const SweepData& data,
                                      const std::vector<SweepTestDrive>& test, const std::vector<std::size_t>& testFrames,
                                      const RegionOfInterest& roi, const JobControl& job = {});

}  // namespace digihead
