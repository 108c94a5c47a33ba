#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include "annotate/frame_annotator.h"
#include "annotate/review_order.h"
#include "appearance/appearance_model.h"
#include "common/progress.h"
#include "eval/sweep.h"

namespace digihead {

/// In which order the simulated annotator paints frames:
///  - Doubt: the workbench's review queue (reviewOrder()), re-ranked after every step;
///  - Sequential: n frames spread evenly over the drive (every (N/n)-th), each n afresh;
///  - Random: the first n of a seeded shuffle.
enum class ReviewOrderKind { Doubt, Sequential, Random };
std::string reviewOrderKindName(ReviewOrderKind order);
/// @throws std::invalid_argument for anything but "doubt", "sequential", "random"
ReviewOrderKind parseReviewOrderKind(const std::string& name);

/// How the Doubt order measures a frame's region doubt:
///  - UnsureShare: the share of pixels with |P(safe) − 0.5| < unsureBand (the workbench's review queue, regionDoubt());
///  - ExpectedError: the mean of min(P, 1 − P), the errors a calibrated annotator expects to make there.
enum class RegionDoubt { UnsureShare, ExpectedError };
std::string regionDoubtName(RegionDoubt measure);
/// @throws std::invalid_argument for anything but "unsure", "expected-error"
RegionDoubt parseRegionDoubt(const std::string& name);

/// The Doubt order's first frame, painted before any annotator exists to doubt with:
///  - Middle: the middle of the pool, as Sequential with n = 1;
///  - Representative: the appearance medoid of the pool (representativeFrame()).
enum class FirstFrame { Middle, Representative };
std::string firstFrameName(FirstFrame rule);
/// @throws std::invalid_argument for anything but "middle", "representative"
FirstFrame parseFirstFrame(const std::string& name);

struct ReviewCurveOptions {
  Annotator annotator = Annotator::Classifier;
  std::vector<ReviewOrderKind> orders{ReviewOrderKind::Doubt, ReviewOrderKind::Sequential};
  int maxHandFrames = 30;  ///< steps 1 … this many hand frames (at most the pool)
  int every = 1;           ///< the pool: every k-th frame with a gold mask (the others are still scored)
  /// Completeness levels the accuracy is read at (over all frames).
  std::vector<double> completenessLevels{0.5, 0.6, 0.7, 0.8};
  double threshold = 0.9;  ///< the fixed-threshold tally (ThresholdRule)
  /// The goal: the hand frames an order needs until accuracy at `targetCompleteness` reaches `targetAccuracy`.
  double targetAccuracy = 0.97, targetCompleteness = 0.7;
  /// More accuracies at the target completeness whose hand frames each order reports (ReviewCurve::handFramesToReach).
  std::vector<double> reachLevels{0.97, 0.98, 0.99, 0.995, 0.999};
  AppearanceOptions appearance;        ///< the classifier's training (block = the sweep's cell)
  GridMode gridMode = GridMode::Shrink;  ///< the grids' mode (Annotator::Grid)
  ReviewOrderOptions doubt;            ///< the doubt score of the Doubt order
  RegionDoubt regionDoubt = RegionDoubt::UnsureShare;
  FirstFrame firstFrame = FirstFrame::Middle;  ///< the Doubt order's first frame
  std::uint64_t seed = 1;              ///< the Random order's shuffle
};

/// The drive's annotation after n hand frames: hand masks where painted, the
/// annotator's elsewhere.
struct ReviewCurvePoint {
  int handFrames = 0;
  int added = -1;  ///< the frame painted at this step (Sequential: none, −1)
  /// Over all frames (a hand frame's gold pixels count as classified and
  /// correct, ahead of every auto pixel), per completeness level; NaN where
  /// the curve does not reach it.
  std::vector<double> accuracyAt;
  double accuracyAtTarget = 0;  ///< the same at ReviewCurveOptions::targetCompleteness
  /// Over the frames without a hand mask only, at the target completeness.
  double autoAccuracyAtTarget = 0;
  SweepTally atThreshold;  ///< all frames at ReviewCurveOptions::threshold
  double seconds = 0;      ///< train + annotate + score of this step
};

struct ReviewCurve {
  ReviewOrderKind order = ReviewOrderKind::Doubt;
  std::vector<ReviewCurvePoint> points;  ///< handFrames 1, 2, …
  /// The fewest hand frames whose accuracyAtTarget ≥ targetAccuracy; none if never.
  std::optional<int> handFramesToTarget;
  /// The same for each of ReviewCurves::reachLevels.
  std::vector<std::optional<int>> handFramesToReach;
};

struct ReviewCurves {
  std::string annotator;
  std::string regionDoubt;  ///< regionDoubtName() of the measure the Doubt order used
  std::string firstFrame;   ///< firstFrameName() of the Doubt order's first frame
  std::vector<double> levels;
  std::vector<double> reachLevels;
  double targetAccuracy = 0, targetCompleteness = 0, threshold = 0;
  std::size_t frames = 0;  ///< frames with a gold mask (all scored)
  std::size_t pool = 0;    ///< frames the orders may paint
  std::vector<ReviewCurve> curves;
  double seconds = 0;

  /// handFramesToTarget of Doubt over that of Sequential; none unless both reached it.
  std::optional<double> doubtOverSequential() const;
  nlohmann::json toJson() const;  ///< schema in docs/workbench.md, "review-curve"
  std::string toText() const;
};

/// Simulates the annotation loop on one drive with its gold masks as the
/// annotator: `train` and `test` describe the same drive (its gold folder both
/// trains and scores), so every gold frame is a test frame and a candidate.
/// At each step the order proposes a frame, the "annotator" paints it (its
/// gold mask becomes a hand mask), the annotator is retrained on every hand
/// frame (the grids rebuilt, or the classifier trained as trainSweepDrawModel()
/// does) and the drive re-annotated and scored. Sequential starts from the
/// middle of the pool, Doubt from ReviewCurveOptions::firstFrame.
/// @throws std::invalid_argument when train and test are not one drive, for a
///         block that is not the sweep's cell, an empty pool; InputError; JobCancelled
ReviewCurves runReviewCurves(const SweepData& data, const std::vector<SweepTrainDrive>& train,
                             const std::vector<SweepTestDrive>& test, const SweepOptions& sweep,
                             const ReviewCurveOptions& options, const JobControl& job = {});

/// The curves as a plot: the error (1 − accuracy, log axis) at the target
/// completeness against hand frames, one colour per order, the target dashed.
cv::Mat plotReviewCurves(const ReviewCurves& curves);

}  // namespace digihead
