#pragma once

#include <cstddef>
#include <vector>

#include "movement/movement_evaluation.h"
#include "movement/movement_estimate.h"

namespace digihead {

/// When a visual estimate is replaced by the accelerometer's (beyond the
/// thesis: section 4.7.3 names glare, close uniform walls and too few points
/// as where vision fails, and those are exactly what the detectors flag; klt
/// also flags a pair that held too few tracks and was answered by its
/// one-frame steps alone).
struct FusionOptions {
  /// A visual estimate with any of these flags is "flagged". Not kNoPose:
  /// since klt answers those frames from its composed one-frame steps, the
  /// visual estimate there beats the accelerometer's (full-length drives:
  /// 0.00 % adjacency error on them against 0.47–11.2 % for the accelerometer;
  /// docs/accelerometer.md).
  unsigned flagMask = kUniformTexture | kGlare | kNoEstimate | kFromSteps;
  /// A valid visual estimate below this confidence is flagged too (0 = off).
  double minConfidence = 0;
  /// Innovation gate (0 = off): a flagged frame whose visual estimate lies
  /// within gateSigmas · accelSigmaPx of the accelerometer's keeps the visual
  /// one, which is the more precise where the two agree; only a visual
  /// estimate the accelerometer contradicts is replaced.
  double gateSigmas = 3;
  double accelSigmaPx = 0;  ///< the accelerometer estimate's error (cross-validated RMS); ≤ 0: no gate
};

struct FusionResult {
  /// One per visual estimate, same order: the visual estimate, or for a
  /// flagged frame with a valid accelerometer estimate, the accelerometer's
  /// shift and confidence with the visual flags kept (kNoEstimate cleared)
  /// and kFromAccelerometer set.
  std::vector<MovementEstimate> fused;
  std::vector<int> flaggedFrames;    ///< frames whose visual estimate was flagged, ascending
  std::size_t fromAccelerometer = 0; ///< flagged frames that took the accelerometer's estimate
  std::size_t keptByGate = 0;        ///< flagged frames whose visual estimate the accelerometer agreed with
};

/// Whether fusion treats `visual` as unreliable.
bool visionFlagged(const MovementEstimate& visual, const FusionOptions& o = {});

/// Fuses per frame; `visual` and `accel` are matched by frame number (any
/// order; frames only in `accel` are ignored).
FusionResult fuseMovement(const std::vector<MovementEstimate>& visual, const std::vector<MovementEstimate>& accel,
                          const FusionOptions& o = {});

/// Error on exactly the vision-flagged frames, before and after fusion.
struct FlaggedFramesScore {
  MovementScore visual;  ///< the visual estimates on the flagged gold frames
  MovementScore fused;   ///< the fused estimates on the same frames
};

/// Scores both estimate vectors on the gold frames that are in `flaggedFrames`.
FlaggedFramesScore scoreFlaggedFrames(const std::vector<GoldMovement>& gold, const FusionResult& fusion,
                                      const std::vector<MovementEstimate>& visual, int frameWidth,
                                      const MovementClassifier& classifier = MovementClassifier{});

}  // namespace digihead
