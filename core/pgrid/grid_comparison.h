#pragma once

#include <opencv2/core/mat.hpp>

#include "pgrid/region_of_interest.h"
#include "pgrid/pgrid_set.h"

namespace digihead {

/// Where two grid sets (e.g. of two drives) classify one movement class
/// differently (thesis Figures 53–54), at one cell size and threshold.
struct GridComparison {
  cv::Mat labelsA, labelsB;  ///< CV_8UC1 RegionLabel per pixel (cells expanded to the frame)
  /// Figure 53's colours (BGR, frame size): A's safe area blue, B's aqua, both
  /// grey-blue, purple where one says safe and the other unsafe, dark grey elsewhere.
  cv::Mat image;
  double differ = 0;    ///< share of ROI pixels labelled differently
  double conflict = 0;  ///< share of ROI pixels safe in one and unsafe in the other
};

/// @throws std::invalid_argument if the sets differ in size, for a bad threshold or ROI
GridComparison compareGrids(const PGridSet& a, const PGridSet& b, MovementClass c, int cell, double threshold,
                            const RegionOfInterest& roi = {}, const GridWeights& weights = {});

}  // namespace digihead
