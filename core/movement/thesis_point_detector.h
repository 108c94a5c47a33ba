#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>

#include "movement/movement_detector.h"

namespace digihead {

/// The thesis's visual point tracker (section 4.6, after Arthur's Interesting
/// Point Matching [ARTH04]), registered as "thesis".
///
/// 1. Integral images of the frame's colour channels give the mean colour of
///    square blocks of kBlockSizes px (input pixels). Around each pixel sit
///    four blocks of each size: left, right, above and below it.
/// 2. Interestingness = Σ over sizes and channels of |left − right| +
///    |above − below| (mean over channels): the contrast between opposing
///    blocks, high on edges and highest on corners. The kMaxPoints most
///    interesting local maxima (radius kSuppressionRadius) are kept.
/// 3. A point's descriptor is the same block means (4 blocks × sizes ×
///    channels). Each point of frame t−lag is paired with the point of frame t
///    of the smallest L1 descriptor distance inside the search window
///    (options maxShiftFraction / maxShiftYFraction): one vector per pair.
/// 4. composeVectors(): vectors more than one sample deviation from the mean
///    on x or y are removed; the mean of the rest is the movement.
/// Works on colour (as the thesis) or greyscale; its preferred input is the
/// full-size colour frame.
class ThesisPointDetector final : public MovementDetector {
 public:
  static constexpr int kBlockSizes[3] = {4, 8, 16};
  static constexpr int kMaxPoints = 300;
  static constexpr int kSuppressionRadius = 4;
  /// Below this interestingness (grey levels of summed contrast) a pixel is
  /// not a point at all: a uniform frame yields kUniformTexture, not a guess.
  static constexpr float kMinInterest = 24.0f;
  static constexpr int kMinVectors = 5;

  explicit ThesisPointDetector(MovementDetectorOptions o) : MovementDetector(o) {}
  MovementDetection detect(const cv::Mat& earlier, const cv::Mat& later) const override;
  std::string name() const override { return "thesis"; }
  FrameMode preferredFrameMode() const override { return FrameMode::Color; }

  /// An interesting point: position in input pixels, interestingness, descriptor.
  struct Point {
    cv::Point pos;
    float interest = 0;
    std::vector<float> descriptor;
  };
  /// Steps 1–3 for one frame (exposed for tests and the GUI).
  static std::vector<Point> interestingPoints(const cv::Mat& frame);
};

}  // namespace digihead
