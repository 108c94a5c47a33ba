#pragma once

#include <cstdint>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// The part of a frame that is evaluated, as fractions of its size (thesis
/// 5.3: the lower half). Pixel rows ⌊top·H⌋ … ⌊bottom·H⌋ − 1 and columns
/// ⌊left·W⌋ … ⌊right·W⌋ − 1 are in; for 640×480 the default is rows 240–479.
struct RegionOfInterest {
  double top = 0.5;
  double bottom = 1.0;
  double left = 0.0;
  double right = 1.0;

  /// @throws std::invalid_argument unless 0 ≤ left < right ≤ 1 and 0 ≤ top < bottom ≤ 1
  cv::Rect rect(cv::Size frame) const;
};

/// Pixel tallies of an automatic annotation against a gold one (thesis 5.3,
/// reading note 12). Tallies add up over frames, so a drive's score is the
/// sum of its frames' (pixel-weighted, as the thesis's area measures are).
struct RegionScore {
  std::uint64_t roiPixels = 0;
  std::uint64_t goldPixels = 0;       ///< gold says safe or unsafe
  std::uint64_t classified = 0;       ///< … and the annotator says safe or unsafe
  std::uint64_t correct = 0;          ///< … and they agree
  std::uint64_t silentPixels = 0;     ///< gold leaves unannotated
  std::uint64_t silentAnnotated = 0;  ///< … where the annotator says safe or unsafe

  /// classified / goldPixels (NaN if no gold pixel).
  double completeness() const;
  /// correct / classified (NaN if nothing classified).
  double accuracy() const;
  /// silentAnnotated / silentPixels: how much of the area the gold is silent
  /// about gets annotated anyway (NaN if the gold is silent nowhere).
  double silentAnnotatedShare() const;

  RegionScore& operator+=(const RegionScore& o);
};

/// Scores `predicted` against `gold` (both CV_8UC1 RegionLabel masks of one
/// size) over the region of interest.
/// @throws std::invalid_argument for mismatched sizes or types
RegionScore evaluateRegions(const cv::Mat& predicted, const cv::Mat& gold, const RegionOfInterest& roi = {});

}  // namespace digihead
