#pragma once

#include <vector>

#include <opencv2/core/types.hpp>

namespace digihead {

/// The thesis's vector composition (section 4.6, Figure 24), step by step so
/// the GUI can show what was rejected.
struct VectorComposition {
  cv::Point2d mean;    ///< mean of all vectors (x and y separately)
  cv::Point2d stddev;  ///< sample standard deviation (n − 1) of x and of y
  std::vector<bool> kept;  ///< per input vector: within one deviation on both axes
  int keptCount = 0;
  /// Mean of the kept vectors — the movement vector. NaN if no vector was given.
  cv::Point2d result;
};

/// Removes every vector whose x or y component lies MORE than one sample
/// standard deviation (n − 1) from the mean of that component, and averages
/// the rest. A component exactly one deviation away is kept (the test is
/// |v − mean| ≤ stddev). With one vector the deviation is 0 and it is kept.
/// If no vector is within on both axes at once, `result` is the overall mean.
/// Units are whatever the vectors use (pixels).
VectorComposition composeVectors(const std::vector<cv::Point2d>& vectors);

}  // namespace digihead
