#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/progress.h"
#include "drive/drive.h"
#include "eval/sweep.h"
#include "pgrid/class_source.h"

namespace digihead {

/// Which frames a sweep scores: the hand-annotated ones, or every frame with a gold mask.
enum class TestFrames { Annotated, All };
/// "annotated" | "all". @throws std::invalid_argument otherwise
TestFrames parseTestFrames(const std::string& text);
std::string testFramesName(TestFrames frames);

/// Where a sweep's train and test descriptions take their masks and classes
/// from (the options of `digihead-cli sweep`, shared with the workbench's
/// Evaluate pane so both describe a drive the same way), parsed at that edge.
struct SweepSources {
  MaskSource trainMasks = MaskSource::Hand;      ///< masks that build the grids: hand, or the truth of every frame
  ClassSource trainClasses = VisualMethod{"klt"};  ///< class of a training frame without a hand dot
  MaskSource gold = MaskSource::Hand;            ///< gold masks
  TestFrames testFrames = TestFrames::Annotated;  ///< frames scored
  ClassSource testClasses = VisualMethod{"klt"};   ///< class of a test frame
};

/// A drive's training description: its masks (per `sources.trainMasks`), classed by
/// the hand dots, else by `sources.trainClasses` (a detector is run on the masked frames).
/// @throws InputError (also for a source the drive does not have), JobCancelled
SweepTrainDrive sweepTrainDrive(const Drive& drive, const SweepSources& sources, const JobControl& job = {});
/// A drive's test description (per `sources.gold`, `testFrames`, `testClasses`).
SweepTestDrive sweepTestDrive(const Drive& drive, const SweepSources& sources, const JobControl& job = {});

/// The training frames of one sub-sample draw, exactly as runSweep() draws them
/// for repeat `repeat` (indices into data.trainFrames(), ascending).
std::vector<std::size_t> sweepDraw(const SweepEvaluator& evaluator, double rate, std::uint64_t seed, int repeat);

/// Accuracy and completeness of one (sub-sample, threshold) point for one mode
/// under the thesis protocol (every test frame scored), averaged over
/// `repeats` draws as runSweep() does — the same numbers as its SweepPoint.
/// The class grids of each draw are cached per sub-sample, so moving the
/// threshold only re-evaluates. computeDraws() is const and may run on another
/// thread (while nothing calls the non-const members); the rest is single-threaded.
class SweepPointEvaluator {
 public:
  SweepPointEvaluator(const SweepData& data, const SweepOptions& options);
  SweepPointEvaluator(const SweepPointEvaluator&) = delete;
  SweepPointEvaluator& operator=(const SweepPointEvaluator&) = delete;

  struct Point {
    SweepStat accuracy, completeness;
  };
  /// The class grids (by classifier index, ROI cells) of every draw at a sub-sample.
  using Draws = std::vector<std::vector<std::vector<CellCounts>>>;

  /// @throws std::invalid_argument for a threshold outside [0.5, 1) or a rate outside (0, 1]
  Point evaluate(double subsample, double threshold);
  /// The point from given draws (no cache involved).
  Point evaluate(const Draws& draws, double threshold) const;
  /// Draws the sub-samples of a rate and sums their grids (the slow part: ms per draw).
  Draws computeDraws(double subsample) const;
  /// Caches draws computed elsewhere; a few rates stay cached.
  void addDraws(double subsample, Draws draws);
  bool hasDraws(double subsample) const;
  /// The class grids of one draw at a sub-sample (computed if not cached).
  const std::vector<std::vector<CellCounts>>& grids(double subsample, int repeat = 0);
  const SweepEvaluator& evaluator() const { return m_evaluator; }

 private:
  const Draws& drawGrids(double subsample);

  const SweepData& m_data;
  SweepOptions m_options;
  SweepEvaluator m_evaluator;
  SweepEvaluator::GoldSums m_gold;
  std::map<std::int64_t, Draws> m_cache;  // by rate in millionths
};

}  // namespace digihead
