#pragma once

#include <vector>

#include "annotate/frame_annotator.h"
#include "appearance/appearance_annotation.h"
#include "appearance/appearance_model.h"
#include "common/progress.h"
#include "eval/sweep.h"

namespace digihead {

struct AppearanceSweepOptions {
  /// Appearance annotators scored beside the grid modes (Classifier, Combined;
  /// Grid is ignored: the grid modes are SweepOptions::modes).
  std::vector<Annotator> annotators;
  /// Training options of the per-draw models (block must equal the sweep's cell).
  AppearanceOptions appearance;
  /// A fixed model scored at every point instead of one trained per draw
  /// (nullptr: train). With it nothing is trained, and honesty is the
  /// caller's: the model must not have been trained on the test frames.
  const AppearanceModel* model = nullptr;
};

/// runSweep() for the grid modes, plus a threshold × sub-sample sweep of each
/// appearance annotator on the same draws, as points and equal-completeness
/// points whose `annotator` names it (so the same tables compare them).
///
/// Trained per draw (options.model null): at each sub-sample rate and repeat
/// the model is trained on the drawn training frames' painted masks
/// (trainSweepDrawModel(), as evaluateAppearance() trains it) and scored on
/// heldOutTestFrames(): the drawn frames are never scored, so a test frame's
/// gold never trains the model that scores it. Protocol "honest" when the
/// training and test drives overlap (the only one: there is no honest reading
/// of "test on the training frames" for a learner), else "thesis" (every test
/// frame, as runSweep names it for separate drives).
///
/// Fixed model: every test frame is predicted once; the points have the
/// grids' protocols ("thesis": every test frame; "honest" when the drives
/// overlap: the frames not drawn at that rate and repeat).
///
/// Confidences are thresholded like grid values (ThresholdRule: ≥ T safe,
/// ≤ 1 − T unsafe, else unsure) at every SweepOptions::thresholds entry; the
/// tallies and curves are AppearanceScores::tally() and curve().
/// @throws std::invalid_argument if the block and cell sizes differ or the
///         model's frame size is not the drives'; InputError; JobCancelled
SweepResult runAppearanceSweep(const SweepData& data, const std::vector<SweepTrainDrive>& train,
                               const std::vector<SweepTestDrive>& test, const SweepOptions& options,
                               const AppearanceSweepOptions& appearance, const JobControl& job = {});

}  // namespace digihead
