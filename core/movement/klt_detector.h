#pragma once

#include "movement/movement_detector.h"

namespace digihead {

struct KltPreparedFrame;

/// The modern tracker, registered as "klt": corners tracked with pyramidal
/// Lucas–Kanade, checked forward–backward, and a robust yaw fit that favours
/// distant points. Steps (work resolution: the input halved while wider than
/// kWorkWidth and taller than kWorkHeight px; greyscale):
///  1. Seeds for LK. In a drive run (detectPreparedChain()) every frame was
///     prepared after the one before it, which tracked that one-frame step
///     (corners, LK both ways, a RANSAC similarity); the lag steps from t−lag
///     to t composed carry each corner of t−lag to where it should be in t,
///     so however fast the turn, LK only corrects a small residual. Without a
///     whole chain (a pair on its own, a missing frame between): coarse to
///     fine — at the pyramid level about kCoarseWidth px wide the central part
///     of frame t−lag is located in frame t by normalised cross-correlation
///     over ±maxShiftFraction of the width.
///  2. Corners (minimum-eigenvalue, spread over a kGridColumns × kGridRows
///     grid, kCornersPerCell a cell and kCentreCornersPerCell in the 2×2
///     cells at the centre) of frame t−lag are tracked into frame t with pyramidal LK
///     (kLkLevels levels) from the guess, then back; a point whose
///     back-tracked position misses its start by > kForwardBackwardPx is dropped.
///  3. With a known focal length (options.focalPx), each track is turned into
///     the yaw angle that would explain it (pinhole), i.e. into the shift it
///     predicts for the image centre; so points at the edge of the frame,
///     which move further in a turn, agree with the centre. Without one the
///     track's own horizontal shift is used.
///  4. Exhaustive one-point consensus (every track is a hypothesis; RANSAC
///     without the randomness, so results are reproducible): a track agrees
///     if its centre shift is within kInlierPx and its vertical shift within kInlierYPx. Votes are
///     weighted towards the upper part of the frame (the horizon and beyond:
///     distant points; near road, grass and parallax sit low) and towards the
///     centre column (least horizontal parallax when driving forward). The estimate
///     is the weighted mean of the best hypothesis's agreeing tracks.
///  5. With a known focal length, the relative pose: rotation R and
///     translation direction t fitted to all tracks by robust Gauss–Newton on
///     their Sampson epipolar distances (Cauchy weights of scale
///     kPoseInlierPx), started at step 4's yaw and straight ahead. Near
///     roadside trees and grass, which mislead step 4 in bends, now help:
///     their parallax is what fixes t. The pose is used when at least
///     kMinPoseInliers tracks within kPoseInlierPx of their epipolar line lie
///     in front and nearer than kMaxDepthBaselines (farther ones fit any t),
///     the camera moved mostly forward (|t_z| ≥ kMinForwardTranslation) and R
///     moves the centre within kPoseGatePx of step 4's estimate; else step
///     4's estimate stands.
///  6. The centre's own parallax. The truth of a movement is where the scene
///     point at the centre of frame t−lag went, so a near point (the road
///     20 m ahead on a mountain road) moves more than R alone says. Each pose
///     inlier's inverse depth ρ (in baselines: the point seen along ray d
///     lands on R·d + ρ·t) is solved by least squares; ρ at the centre is
///     their mean weighted by a Gaussian of kCentreSigmaPx around the centre,
///     and the estimate is the projection of R·(0,0,1) + ρ·t. Where the
///     inliers near the centre lie on a plane seen from above — the road the
///     centre looks at — ρ is that plane's at the centre instead
///     (groundPlaneInverseDepth: the road's own tracks below the centre are
///     mostly lost, so the mean is that of farther things and about half the
///     road's ρ; docs/decisions.md). With too little weight nearby (under
///     kMinCentreWeight, e.g. the centre is on the sky) and no plane, the
///     centre is taken as far: R alone; so it is when the parallax would
///     exceed kMaxParallaxPx (a poorly fixed t, not the scene).
/// Where the pair found no trustworthy pose (kNoPose), the composed steps'
/// centre shift (their yaw angles summed) is the answer rather than step 4's
/// consensus; where it held fewer than kMinTracks tracks, too (kFromSteps).
/// Confidence: the chance that the estimate's class is right (kBaseErrorPx).
/// Flags: kUniformTexture (no corner above an absolute strength),
/// kTooFewPoints (fewer than kMinTracks tracks: the steps' answer or no
/// estimate; fewer than kMinInliers agreeing: an estimate, flagged),
/// kGlare (over a quarter of frame t saturated), kNoPose (a focal length was
/// given but steps 5–6 found no trustworthy pose: the answer is step 4's
/// consensus, whose error on mountain bends is ten times the pose's).
class KltDetector final : public MovementDetector {
 public:
  static constexpr int kWorkWidth = 400;   ///< halve while wider than this …
  static constexpr int kWorkHeight = 200;  ///< … and taller than this (wide KITTI frames stay 188 rows)
  static constexpr int kCoarseWidth = 80;
  static constexpr int kGridColumns = 8;
  static constexpr int kGridRows = 6;
  static constexpr int kCornersPerCell = 4;
  static constexpr int kCentreCornersPerCell = 16;  ///< in the 2×2 cells at the centre (docs/movement.md)
  static constexpr int kLkLevels = 2;
  static constexpr int kLkWindow = 9;  ///< 8 SIMD pixels + 1 in OpenCV 4.6's LK rows (docs/movement.md)
  static constexpr double kForwardBackwardPx = 0.5;  ///< work pixels
  static constexpr double kInlierPx = 1.0;           ///< work pixels, horizontal
  /// Vertical agreement is looser: driving forward, even fairly distant
  /// points move vertically by different amounts (expansion from the horizon).
  static constexpr double kInlierYPx = 3.0;
  static constexpr int kMinTracks = 8;
  static constexpr int kMinInliers = 5;
  /// Minimum-eigenvalue floor (grey levels², 3×3 Sobel window) below which no
  /// corner counts: noise and JPEG blocks on a blank wall stay below it.
  static constexpr float kMinCornerStrength = 2e-4f;
  static constexpr double kPoseInlierPx = 0.5;  ///< work pixels from the epipolar line
  static constexpr int kMinPoseInliers = 8;
  static constexpr double kMaxDepthBaselines = 50;  ///< as OpenCV's recoverPose
  static constexpr double kMaxParallaxPx = 25.0;   ///< work pixels
  static constexpr double kMinForwardTranslation = 0.7;
  static constexpr double kPoseGatePx = 6.0;  ///< work pixels
  static constexpr double kCentreSigmaPx = 40.0;  ///< work pixels
  static constexpr double kMinCentreWeight = 0.5;

  /// The one-frame steps between t−lag and t (prepareAfter()): corners of
  /// each frame tracked into the next from the coarse guess, a similarity
  /// fitted by RANSAC within kStepInlierPx work pixels.
  static constexpr double kStepInlierPx = 1.0;
  static constexpr std::size_t kStepCorners = 96;  ///< about this many of the frame's corners track a step
  /// Confidence of an estimate that only the composed steps give (the pair
  /// itself held fewer than kMinTracks tracks).
  static constexpr double kStepsOnlyConfidence = 0.05;
  /// The confidence is the chance that the estimate's class is right under a
  /// normal error of spread √(base² + (disagreement/2)² + (parallax/2)²):
  /// base kBaseErrorPx (full px at 640 px wide, scaled with the width); the
  /// disagreement with the composed one-frame steps, or kNoCrossCheck work px
  /// where there are none; the parallax added to the rotation.
  static constexpr double kBaseErrorPx = 0.5;
  static constexpr double kNoCrossCheck = 5.0;

  explicit KltDetector(MovementDetectorOptions o) : MovementDetector(o) {}
  MovementDetection detect(const cv::Mat& earlier, const cv::Mat& later) const override;
  /// Greyscale, work-size reduction, glare (kAsLater), corners (kAsEarlier),
  /// the coarse level and the LK pyramid: everything of a detection that
  /// depends on one frame only. detect() is prepare() of both frames and
  /// detectPrepared(), so the two paths agree bit for bit.
  std::unique_ptr<const PreparedFrame> prepare(const cv::Mat& frame, unsigned roles = kAsBoth) const override;
  MovementDetection detectPrepared(const PreparedFrame& earlier, const PreparedFrame& later) const override;
  /// prepare() plus the one-frame step from `previous` (if given) to this frame.
  std::unique_ptr<const PreparedFrame> prepareAfter(const cv::Mat& frame, const PreparedFrame* previous) const override;
  bool tracksThroughFrames() const override { return true; }
  /// The pair t−lag → t tracked from seeds carried through the composed
  /// one-frame steps (so a fast turn's large shift never outruns LK), and the
  /// steps' own answer where the pair holds too few tracks (kFromSteps);
  /// without a whole chain of steps, detectPrepared() of the ends.
  MovementDetection detectPreparedChain(std::span<const PreparedFrame* const> chain) const override;
  std::string name() const override { return "klt"; }

 private:
  std::unique_ptr<KltPreparedFrame> prepareKlt(const cv::Mat& frame, unsigned roles) const;
  FrameMode preferredFrameMode() const override { return FrameMode::GrayHalf; }
};

}  // namespace digihead
