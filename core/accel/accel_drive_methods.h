#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "accel/accel_model.h"
#include "accel/movement_fusion.h"
#include "common/progress.h"
#include "drive/drive.h"
#include "movement/drive_movement_detection.h"
#include "movement/movement_calibration.h"
#include "movement/movement_evaluation.h"
#include "movement/movement_estimate.h"

namespace digihead {

/// How the accelerometer methods get their model on a drive.
struct AccelMethodOptions {
  /// A trained model (AccelModel::load); without one the methods train on
  /// the drive's own gold frames (see accelMethodEstimates()).
  std::optional<AccelModel> model;
  GoldMovementSource gold = GoldMovementSource::HandElseTruth;  ///< the labels of a model trained on the drive itself
  AccelFeatureOptions features{false, 10};      ///< features when training without a model (thesis: smoothed by 10)
  CrossValidationOptions cv;                   ///< folds when training without a model
  /// The visual method "fused" starts from: a detector, or a calibrated one
  /// ("klt-cal", the default since it is the better of the two; its
  /// calibration is `visualCalibration`, else the drive's own hand dots).
  std::string visualMethod = "klt-cal";
  DriveDetectionOptions visual;                ///< how that detector runs
  std::optional<MovementCalibration> visualCalibration;
  /// The accelerometer replaces the frames vision flags (no estimate, too
  /// few points, uniform texture, glare, no pose) unless it agrees with vision there
  /// within the gate (FusionOptions::gateSigmas of its own σ). A confidence floor
  /// helped while klt was weaker (0.3, then 0.05 after the pose steps); with
  /// the centre corners every floor from 0 to 0.03 gives the same result on
  /// the sample drives and 0.05 already loses a row (docs/accelerometer.md),
  /// so there is none.
  FusionOptions fusion;
};

/// The evaluation's accelerometer methods:
///   accel-lsq, accel-tree    least squares / decision tree
///   accel-lsq-train, accel-tree-train   the thesis's training-set figure (no model only)
///   fused                    `visualMethod` with vision-flagged or low-confidence frames from the accelerometer
///                            (the model's learner; without a model, whichever of least squares and the
///                            tree has the lower cross-validated error on the drive's gold frames)
std::vector<std::string> accelMethodNames();
bool isAccelMethod(const std::string& method);
/// Every method that detects a drive's movement (`detect --method`): the
/// visual ones (visualMethodNames()), then accel-lsq, accel-tree and fused.
std::vector<std::string> detectionMethodNames();

/// Estimates of `method` for `frames` of `drive`, following `frames`.
/// With a model: the model applied to every frame (kNoEstimate where the
/// frame is too early for a feature row; accel-lsq/accel-tree must match the
/// model's learner). Without one: the drive's gold frames (from o.gold) are
/// the training rows; a gold frame gets its 10-fold cross-validated estimate
/// (…-train: the estimate of the model trained on all rows), any other frame
/// the estimate of the model trained on all rows.
/// @throws std::invalid_argument for an unknown method or a learner mismatch;
///         InputError for a missing accel.csv or gold standard
std::vector<MovementEstimate> accelMethodEstimates(const Drive& drive, const std::string& method,
                                                   const std::vector<int>& frames, const AccelMethodOptions& o,
                                                   const JobControl& job);

/// Same for the present frames of `range` (the `detect` command's frames).
std::vector<MovementEstimate> accelMethodEstimates(const Drive& drive, const std::string& method, const FrameRange& range,
                                                   const AccelMethodOptions& o, const JobControl& job);

/// An AccelMethodOptions with the model at `modelPath` loaded (none if empty).
/// @throws InputError for a bad model file
AccelMethodOptions accelMethodOptions(const std::string& modelPath,
                                      GoldMovementSource gold = GoldMovementSource::HandElseTruth);

/// Fusion on one drive, with what the report needs.
struct DriveFusion {
  std::vector<MovementEstimate> visual, accel;
  FusionResult fusion;
  AccelLearner learner = AccelLearner::DecisionTree;  ///< the accelerometer learner fused
  double accelSigmaPx = 0;  ///< its error σ for the gate (cross-validated; from the model file's record with a model)
};
DriveFusion fuseDrive(const Drive& drive, const std::vector<int>& frames, const AccelMethodOptions& o, const JobControl& job);

}  // namespace digihead
