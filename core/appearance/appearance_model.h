#pragma once

#include <filesystem>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "appearance/appearance_prior.h"
#include "appearance/appearance_samples.h"
#include "appearance/random_forest.h"
#include "common/progress.h"
#include "movement/movement_classifier.h"

namespace digihead {

struct AppearanceOptions {
  int block = 5;                    ///< block size in pixels (features and prediction)
  std::size_t capPerLabel = 25000;  ///< training samples kept per label (safe, unsafe)
  double priorShrinkFrames = 4;     ///< k of the class prior (AppearancePrior)
  bool usePrior = true;             ///< false: feature 16 is 0.5 everywhere
  RandomForest::Options forest;
};

/// A Crayons-style appearance classifier: a random forest over BlockFeatures
/// trained from painted pixels, plus the class priors (block-level grid
/// values per movement class) its feature 16 reads. Its output for a frame is
/// a block map of confidences (soft vote share that the block is safe),
/// thresholded by ThresholdRule like a grid's values (see appearance_annotation.h).
class AppearanceModel {
 public:
  static constexpr int kFormatVersion = 1;
  static constexpr const char* kFormatName = "digihead-appearance";

  AppearanceModel() = default;

  /// Trains the forest on `samples`; the priors come from `prior` (ignored if
  /// options.usePrior is false; an empty prior gives 0.5 everywhere).
  /// @throws std::invalid_argument without both safe and unsafe samples; JobCancelled
  static AppearanceModel train(const AppearanceSamples& samples, const AppearancePrior& prior,
                               const AppearanceOptions& options, const JobControl& job = {});

  bool empty() const { return m_forest.empty(); }
  int block() const { return m_block; }
  /// Frame size the priors were built for (empty when the model has none:
  /// then any frame size is accepted).
  cv::Size frameSize() const { return m_frame; }
  const MovementClassifier& classifier() const { return m_classifier; }
  const RandomForest& forest() const { return m_forest; }
  bool hasPrior() const { return !m_prior.empty(); }

  /// The prior block map for class `c` (CV_32FC1; empty if the model has none).
  cv::Mat prior(MovementClass c) const;

  /// Confidence that each block is safe, in [0, 1] (CV_32FC1, rows × cols of
  /// CellLayout{frame size, block()}) for a CV_8UC3 BGR frame of class `c`.
  /// Single-threaded (batch callers run one frame per worker); thread-safe.
  /// @throws std::invalid_argument for an empty model, a bad frame, or a frame
  ///         size other than frameSize() when the model has priors
  cv::Mat predict(const cv::Mat& bgr, MovementClass c) const;

  /// Format in docs/formats.md ("Appearance model"). Written atomically.
  void save(const std::filesystem::path& path) const;
  /// @throws InputError naming the file for a bad header, another version, or a truncated/corrupt payload
  static AppearanceModel load(const std::filesystem::path& path);

  bool operator==(const AppearanceModel& o) const;

 private:
  int m_block = 5;
  cv::Size m_frame;
  MovementClassifier m_classifier;
  std::vector<cv::Mat> m_prior;  // CV_32FC1 per classifier index, or none
  RandomForest m_forest;
};

}  // namespace digihead
