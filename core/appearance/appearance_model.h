#pragma once

#include <filesystem>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "appearance/appearance_calibration.h"
#include "appearance/appearance_prior.h"
#include "appearance/appearance_samples.h"
#include "appearance/boosted_trees.h"
#include "appearance/feature_set.h"
#include "appearance/random_forest.h"
#include "common/progress.h"
#include "movement/movement_classifier.h"

namespace digihead {

/// The learner over the block features.
enum class AppearanceLearner {
  Forest,   ///< RandomForest (ours; fast to train, for the workbench's interactive retrain)
  Boosted,  ///< BoostedTrees (XGBoost)
};
const char* appearanceLearnerName(AppearanceLearner l);
/// "forest" or "boosted". @throws std::invalid_argument otherwise
AppearanceLearner parseAppearanceLearner(const std::string& name);

struct AppearanceOptions {
  int block = 5;                    ///< block size in pixels (features and prediction)
  std::size_t capPerLabel = 25000;  ///< training samples kept per label (safe, unsafe)
  double priorShrinkFrames = 4;     ///< k of the class prior (AppearancePrior)
  bool usePrior = true;             ///< false: the prior feature is 0.5 everywhere
  FeatureSet features = FeatureSet::rich();
  /// Radius in blocks of the box filter over the confidence map (0 = none):
  /// neighbouring blocks mostly share a label, so averaging their votes
  /// removes isolated mistakes before thresholding.
  int smoothRadius = 2;
  /// Fit AppearanceCalibration out of fold (calibrationFolds models on the
  /// other folds' frames, by frame), so that T means P(safe) and `combined`
  /// is a fitted stack. Costs calibrationFolds extra learners.
  bool calibrate = true;
  int calibrationFolds = 3;
  AppearanceLearner learner = AppearanceLearner::Forest;
  RandomForest::Options forest;     ///< also the sample seed (forest.seed) for either learner
  BoostedTrees::Options boosted;
};

/// A Crayons-style appearance classifier: a random forest over BlockFeatures
/// trained from painted pixels, plus the class priors (block-level grid
/// values per movement class) its feature 16 reads. Its output for a frame is
/// a block map of confidences (soft vote share that the block is safe),
/// thresholded by ThresholdRule like a grid's values (see appearance_annotation.h).
class AppearanceModel {
 public:
  static constexpr int kFormatVersion = 2;  ///< 1: the classic features and a forest (still read)
  static constexpr const char* kFormatName = "digihead-appearance";

  AppearanceModel() = default;

  /// Trains the forest on `samples`; the priors come from `prior` (ignored if
  /// options.usePrior is false; an empty prior gives 0.5 everywhere).
  /// @throws std::invalid_argument without both safe and unsafe samples; JobCancelled
  static AppearanceModel train(const AppearanceSamples& samples, const AppearancePrior& prior,
                               const AppearanceOptions& options, const JobControl& job = {});

  bool empty() const { return m_forest.empty() && m_boosted.empty(); }
  const FeatureSet& features() const { return m_features; }
  AppearanceLearner learner() const { return m_boosted.empty() ? AppearanceLearner::Forest : AppearanceLearner::Boosted; }
  int block() const { return m_block; }
  int smoothRadius() const { return m_smooth; }
  /// Frame size the priors were built for (empty when the model has none:
  /// then any frame size is accepted).
  cv::Size frameSize() const { return m_frame; }
  const MovementClassifier& classifier() const { return m_classifier; }
  const RandomForest& forest() const { return m_forest; }  ///< empty for a boosted model
  const BoostedTrees& boosted() const { return m_boosted; }  ///< empty for a forest model
  bool hasPrior() const { return !m_prior.empty(); }

  /// The prior block map for class `c` (CV_32FC1; empty if the model has none).
  cv::Mat prior(MovementClass c) const;

  /// Confidence that each block is safe, in [0, 1] (CV_32FC1, rows × cols of
  /// CellLayout{frame size, block()}) for a CV_8UC3 BGR frame of class `c`.
  /// Single-threaded (batch callers run one frame per worker); thread-safe.
  /// @throws std::invalid_argument for an empty model, a bad frame, or a frame
  ///         size other than frameSize() when the model has priors
  cv::Mat predict(const cv::Mat& bgr, MovementClass c) const;

  /// The classifier's and the combined annotator's block maps from one
  /// feature computation. `gridValues` (CV_32FC1 block map, NaN = none) is
  /// the grid the combined annotator stacks; empty: the model's class prior;
  /// without either, combined = classifier.
  struct Confidences {
    cv::Mat classifier, combined;
  };
  Confidences predictBoth(const cv::Mat& bgr, MovementClass c, const cv::Mat& gridValues = {}) const;

  const AppearanceCalibration& calibration() const { return m_calibration; }

  /// Format in docs/formats.md ("Appearance model"). Written atomically.
  void save(const std::filesystem::path& path) const;
  /// @throws InputError naming the file for a bad header, another version, or a truncated/corrupt payload
  static AppearanceModel load(const std::filesystem::path& path);

  bool operator==(const AppearanceModel& o) const;

 private:
  /// The learner's raw score per block (CV_32FC1 block map).
  cv::Mat rawScores(const cv::Mat& bgr, MovementClass c) const;
  /// The learner's raw score of `count` sample rows.
  void learnerRows(const float* rows, std::size_t count, float* out) const;
  cv::Mat smoothed(const cv::Mat& blocks) const;
  int m_block = 5;
  int m_smooth = 0;
  AppearanceCalibration m_calibration;
  cv::Size m_frame;
  MovementClassifier m_classifier;
  std::vector<cv::Mat> m_prior;  // CV_32FC1 per classifier index, or none
  FeatureSet m_features = FeatureSet::classic();
  RandomForest m_forest;
  BoostedTrees m_boosted;
};

}  // namespace digihead
