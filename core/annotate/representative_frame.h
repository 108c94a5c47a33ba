#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "pgrid/region_of_interest.h"

namespace digihead {

class FrameSource;
struct JobControl;

/// What a frame's scored part looks like, for comparing frames: the joint
/// histogram of its BGR pixels inside `roi`, 8 bins a channel (512 values,
/// CV_32F, 1 × 512), summing to 1. An empty region gives all zeros.
cv::Mat appearanceHistogram(const cv::Mat& bgr, const RegionOfInterest& roi);

/// The medoid of `histograms` under the L1 distance: the index whose sum of
/// distances to all the others is least (ties: the lowest index).
/// @throws std::invalid_argument when `histograms` is empty
std::size_t medoidIndex(const std::vector<cv::Mat>& histograms);

/// The frame to paint first, before any annotator exists to doubt with: the
/// appearance medoid of `candidates` (appearanceHistogram() of each inside
/// `roi`), the frame most like the drive's others. It is the cold-start rule
/// of active learning (pick by representativeness until there is a model to
/// be uncertain with); the middle frame ignores what the frames show. With
/// more than `maxCompared` candidates, that many spread evenly over them are
/// compared (the middle of each of equal parts), so the cost stays bounded on
/// hour-long drives. Unreadable frames are skipped.
/// @throws std::invalid_argument when no candidate can be read
int representativeFrame(FrameSource& frames, const std::vector<int>& candidates, const RegionOfInterest& roi,
                        std::size_t maxCompared, const JobControl& job);

}  // namespace digihead
