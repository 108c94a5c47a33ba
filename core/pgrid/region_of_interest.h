#pragma once

#include <opencv2/core/types.hpp>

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

}  // namespace digihead
