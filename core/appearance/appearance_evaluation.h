#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "appearance/appearance_model.h"
#include "common/progress.h"
#include "eval/sweep.h"

namespace digihead {

struct AppearanceEvaluationOptions {
  /// Draws, region of interest, class bands, grid modes and completeness
  /// levels, exactly as the grid sweep uses them (its thresholds are ignored).
  SweepOptions sweep;
  AppearanceOptions appearance;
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

/// Curves of scoreAppearanceModel().
struct AppearanceCurves {
  AccuracyCurve classifier, combined;
  std::size_t frames = 0;
  double seconds = 0;
};

/// Accuracy–completeness curves of one (already trained) model on chosen test
/// frames of `data` (indices into data.testFrames(); frames decoded from
/// test[frame.drive], gold from its gold folder), for the classifier and the
/// combined annotator — what `sweep --annotator classifier|combined --model FILE`
/// needs. The caller is responsible for honesty: the model must not have been
/// trained on these frames (use it for the cross protocol, or use
/// evaluateAppearance(), which trains per draw).
/// @throws InputError for bad frames or masks, std::invalid_argument for a size mismatch, JobCancelled
AppearanceCurves scoreAppearanceModel(const AppearanceModel& model, const SweepData& data,
                                      const std::vector<SweepTestDrive>& test, const std::vector<std::size_t>& testFrames,
                                      const RegionOfInterest& roi, const JobControl& job = {});

}  // namespace digihead
