#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace digihead {

/// What a block score means: the learner's raw output (vote share, boosted
/// probability) is mapped to P(safe) by a logistic fit made out of fold on
/// the painted frames, so that a threshold T means the same for every model
/// and feature set (issue 24), and the `combined` annotator is a fitted
/// stack of classifier and grid instead of their plain mean: where the grid
/// knows better (a familiar layout) it gets the weight, where it misleads
/// (another mount) it loses it.
///
///   classifier  P = σ(a · logit(c) + b)
///   combined    P = σ(a · logit(c) + b · logit(g) + d)
/// c and g are clamped to [kEpsilon, 1 − kEpsilon] first; a grid without a
/// value (NaN) gives the classifier's calibrated value.
struct AppearanceCalibration {
  static constexpr double kEpsilon = 1e-3;

  bool fitted = false;  ///< false: identity (classifier c, combined (c + g) / 2, as version 1 models)
  std::array<double, 2> classifier{1, 0};
  std::array<double, 3> combined{1, 1, 0};
  std::size_t samples = 0;  ///< out-of-fold scores the fit saw
  int folds = 0;

  float applyClassifier(float c) const;
  float applyCombined(float c, float g) const;
};

/// One out-of-fold score: the learner's raw score c of a block of a frame it
/// did not train on, the grid value g it saw, the block's label (1 safe) and
/// its weight.
struct CalibrationPoint {
  float score = 0.5f, grid = 0.5f;
  int label = 0;
  double weight = 1;
};

/// Fits both maps by weighted logistic regression (Newton / IRLS, ridge 1e-3
/// on the slopes, at most 50 steps).
/// @throws std::invalid_argument without both labels
AppearanceCalibration fitCalibration(const std::vector<CalibrationPoint>& points, int folds);

/// Weighted logistic regression of labels on rows of `dims` inputs (an
/// intercept is appended): the coefficients, intercept last. Exposed for tests.
std::vector<double> fitLogistic(const std::vector<std::vector<double>>& x, const std::vector<int>& y,
                                const std::vector<double>& w, double ridge = 1e-3);

}  // namespace digihead
