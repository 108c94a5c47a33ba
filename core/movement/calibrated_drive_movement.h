#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/cross_validation.h"
#include "common/progress.h"
#include "drive/drive.h"
#include "movement/drive_movement_detection.h"
#include "movement/movement_calibration.h"

namespace digihead {

/// The calibrated visual methods: "<detector>-cal" (klt-cal, thesis-cal), the
/// detector's estimates through a MovementCalibration.
bool isCalibratedMethod(const std::string& method);
std::vector<std::string> calibratedMethodNames();
/// Every visual method, the one list the CLI options and the workbench's
/// choices read: each detector and its calibrated form, the default (klt)
/// first, then klt-yaw.
std::vector<std::string> visualMethodNames();

/// "klt-yaw": klt's shift without the centre's parallax — the rotation part
/// alone (MovementEstimate::rotationShiftX), or klt's answer where it has no
/// pose (its one-frame steps, yaw angles summed, already carry no parallax).
/// It measures what a pose-based truth of the pure-yaw kind measures (e.g.
/// KITTI's from survey poses); `klt` measures where the centre's content goes,
/// as hand dots and the synthetic truth do (docs/movement.md).
inline constexpr const char* kYawMethod = "klt-yaw";
/// klt estimates → klt-yaw estimates.
std::vector<MovementEstimate> yawOnly(std::vector<MovementEstimate> klt);
/// "klt-cal" → "klt". @throws std::invalid_argument if `method` is not one
std::string baseDetectorOf(const std::string& method);
/// The detector behind any visual method: "klt-cal" → "klt", "klt" → "klt"
/// (what draws point vectors, or picks the frame mode, for either).
std::string detectorOfVisualMethod(const std::string& method);

struct CalibratedMethodOptions {
  /// A calibration to apply (MovementCalibration::load); without one it is
  /// fitted on the drive's own hand movement dots (annotations/), see below.
  std::optional<MovementCalibration> calibration;
  MovementCalibration::Options fit;
  CrossValidationOptions cv;       ///< folds over the dots when fitting on the drive itself
  DriveDetectionOptions detection; ///< how the base detector runs
};

/// Estimates of a calibrated method for `frames` of `drive`, following `frames`.
/// With a calibration: the base detector's estimates, calibrated. Without:
/// the gains are fitted on the drive's hand movement dots; a frame that is one
/// of those dots gets the gains fitted on the other folds (10-fold
/// cross-validation, so no frame is scored with gains fitted on itself), any
/// other frame the gains fitted on all dots. A drive without hand dots gives
/// no evidence, so the gains stay at the prior's 1: the detector's own answer.
/// @throws std::invalid_argument for an unknown method; InputError for a bad
///         annotations/movement.csv
std::vector<MovementEstimate> calibratedMethodEstimates(const Drive& drive, const std::string& method,
                                                        const std::vector<int>& frames, const CalibratedMethodOptions& o,
                                                        const JobControl& job);

/// Estimates of any visual method for `frames`, following them: a detector
/// ("klt", "thesis": detectDriveMovement with o.detection) or a calibrated
/// one ("klt-cal": calibratedMethodEstimates). The one place a visual method
/// name becomes estimates.
/// @throws std::invalid_argument for an unknown method
std::vector<MovementEstimate> visualMethodEstimates(const Drive& drive, const std::string& method,
                                                    const std::vector<int>& frames, const CalibratedMethodOptions& o,
                                                    const JobControl& job);
/// Same for the present frames of `range` (the `detect` command's frames).
std::vector<MovementEstimate> visualMethodEstimates(const Drive& drive, const std::string& method, const FrameRange& range,
                                                    const CalibratedMethodOptions& o, const JobControl& job);

/// Fits one calibration of `detector` on the hand dots of all `drives`
/// together (what `calibrate-movement` writes).
/// @throws InputError for a drive without annotations/movement.csv
MovementCalibration fitMovementCalibration(const std::vector<Drive>& drives, const std::string& detector,
                                           const CalibratedMethodOptions& o, const JobControl& job);

}  // namespace digihead
