#pragma once

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "pgrid/region_of_interest.h"

namespace digihead {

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
