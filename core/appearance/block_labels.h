#pragma once

#include <opencv2/core/mat.hpp>

namespace digihead {

/// Safe and unsafe pixel counts of every block of a region mask (CV_32SC1,
/// rows × cols of CellLayout{mask.size(), block}); only pixels inside `clip`
/// count (an empty rect means the whole frame).
struct BlockLabelCounts {
  cv::Mat safe, unsafe;
  static BlockLabelCounts of(const cv::Mat& mask, int block, cv::Rect clip = {});
};

/// The training label of every block of a painted mask (CV_8UC1 RegionLabel
/// values, rows × cols of the block layout). Only painted pixels vote: a
/// block is labelled when at least half its pixels are painted and at least
/// 90% of the painted ones agree; otherwise (and always where nothing is
/// painted) it is kUnannotated, which never becomes a training label.
/// @throws std::invalid_argument unless `mask` is a valid region mask (CV_8UC1, values ≤ 2)
cv::Mat blockTrainingLabels(const cv::Mat& mask, int block);

}  // namespace digihead
