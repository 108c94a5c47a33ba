#pragma once

#include <limits>

namespace digihead {

/// Why an estimate is weak or missing (bit flags, combinable).
enum MovementFlag : unsigned {
  kMovementOk = 0,
  kTooFewPoints = 1u << 0,     ///< not enough matched points to trust a mean
  kUniformTexture = 1u << 1,   ///< the frame has too little texture (sky, fog, grass walls)
  kGlare = 1u << 2,            ///< large saturated area (sun glare)
  kNoEstimate = 1u << 3,       ///< nothing could be estimated; shiftX is NaN
  kFromAccelerometer = 1u << 4, ///< the value came from the accelerometer (fusion)
  /// No trustworthy relative pose although one was sought (klt with a focal
  /// length): the shift is the tracks' plain consensus, which misses the
  /// centre's parallax and is often far off in bends
  kNoPose = 1u << 5,
  /// The pair itself held too few tracks (`klt`: a turn too fast for the
  /// lag): the shift is the composition of the one-frame steps between t−lag
  /// and t, with low confidence
  kFromSteps = 1u << 6
};

/// The movement of frame t: where the content at the centre of frame t−lag is
/// seen in frame t, relative to the centre of frame t, in pixels of frame t at
/// full resolution.
///
/// Sign convention (used everywhere): shiftX = dot_x − centre_x. The earlier
/// centre seen further right (shiftX > 0) means the camera yawed left — a left
/// turn produces positive shifts. Classes are named by the sign of shiftX, as
/// in the thesis's Figure 12 (a dot 19 px left of the centre is "Left1").
struct MovementEstimate {
  int frame = 0;
  double shiftX = std::numeric_limits<double>::quiet_NaN();
  double shiftY = std::numeric_limits<double>::quiet_NaN();
  int points = 0;          ///< vectors (matched point pairs) considered
  int inliers = 0;         ///< vectors kept by outlier rejection
  double confidence = 0;   ///< 0 (none) … 1 (certain)
  unsigned flags = kMovementOk;
  /// The part of shiftX the camera's rotation alone explains (the rest is the
  /// parallax of the centre's own scene point), where the detector separates
  /// them (`klt` with a fitted pose); NaN otherwise. MovementCalibration
  /// scales the two parts separately.
  double rotationShiftX = std::numeric_limits<double>::quiet_NaN();

  bool valid() const { return shiftX == shiftX && !(flags & kNoEstimate); }
};

}  // namespace digihead
