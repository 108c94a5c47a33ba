#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "accel/accel_feature_stream.h"
#include "accel/accel_samples.h"
#include "accel/decision_tree_model.h"
#include "accel/least_squares_model.h"
#include "common/cross_validation.h"
#include "movement/movement_classifier.h"
#include "movement/movement_estimate.h"

namespace digihead {

enum class AccelLearner { LeastSquares, DecisionTree };

/// "lsq" / "tree", and back (std::invalid_argument for anything else).
std::string accelLearnerName(AccelLearner l);
AccelLearner accelLearnerFromName(const std::string& name);

struct AccelTrainingOptions {
  AccelLearner learner = AccelLearner::DecisionTree;
  AccelFeatureOptions features;
  LeastSquaresModel::Options leastSquares;
  DecisionTreeModel::Options tree;
  MovementClassifier::Options classes;
};

/// A trained accelerometer movement model: learner + the feature options it
/// was trained with, so it can be applied to any other drive.
///
/// Units: least squares learns the shift in pixels of a frame
/// `classes.referenceWidth` (640) px wide — every drive's gold shift is
/// rescaled to that width before fitting and predictions are scaled back —
/// so a model from a 1280-px drive applies to a 640-px one. The tree learns
/// the Discrete Movement Class, which is width-independent already; its
/// estimate's shift is the middle of the predicted class's band (the
/// outermost band: half a band beyond its inner edge).
class AccelModel {
 public:
  static constexpr int kFormatVersion = 1;
  static constexpr const char* kFormatName = "digihead-accel-model";

  /// Trains on the rows of every set together.
  /// @throws std::invalid_argument if there are no rows
  static AccelModel train(const std::vector<AccelSampleSet>& sets, const AccelTrainingOptions& options);

  const AccelTrainingOptions& options() const { return m_o; }
  MovementClassifier classifier() const { return MovementClassifier(m_o.classes); }

  /// The estimate for one feature row of a frame `frameWidth` px wide:
  /// shiftX in px of that frame, shiftY NaN (the lateral accelerometer says
  /// nothing vertical), confidence kAccelConfidence, flags kMovementOk.
  MovementEstimate estimate(int frame, std::span<const double> row, int frameWidth) const;
  /// Estimates for the frames of a set (same order as set.frames).
  std::vector<MovementEstimate> estimate(const AccelSampleSet& set) const;
  /// Estimates for `frames` of a drive's stream; frames without a feature row
  /// get kNoEstimate. Result follows `frames`.
  std::vector<MovementEstimate> estimate(const AccelFeatureStream& stream, const std::vector<int>& frames,
                                         int frameWidth) const;

  /// Drives, rows and training error recorded at training time (for the file).
  const nlohmann::json& provenance() const { return m_provenance; }
  void setProvenance(nlohmann::json p) { m_provenance = std::move(p); }

  /// The model file (docs/formats.md, "Accelerometer model"): JSON, written atomically.
  void save(const std::filesystem::path& path) const;
  /// @throws InputError naming the file and key for a wrong format name, a
  ///         newer version, features that differ from this build's feature
  ///         set, or a malformed learner
  static AccelModel load(const std::filesystem::path& path);
  nlohmann::json toJson() const;
  static AccelModel fromJson(const nlohmann::json& j, const std::string& name);

  /// Confidence given to accelerometer estimates: the learners give no
  /// calibrated per-frame confidence, so a fixed middling value marks them as
  /// usable but below a well-supported visual estimate.
  static constexpr double kAccelConfidence = 0.5;

 private:
  AccelTrainingOptions m_o;
  std::optional<LeastSquaresModel> m_lsq;
  std::optional<DecisionTreeModel> m_tree;
  nlohmann::json m_provenance = nlohmann::json::object();
};

/// Training-set and 10-fold cross-validated estimates for one drive's rows.
struct AccelValidation {
  std::vector<MovementEstimate> training;        ///< model trained on every row, applied to the same rows
  std::vector<MovementEstimate> crossValidated;  ///< each row predicted by the model of the folds without it
};

/// Trains on `set` and reports both kinds of estimate. With fewer rows than
/// folds, the folds shrink to the row count (leave-one-out).
AccelValidation validateAccel(const AccelSampleSet& set, const AccelTrainingOptions& options,
                              const CrossValidationOptions& cv = {});

}  // namespace digihead
