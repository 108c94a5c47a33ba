#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "movement/movement_classifier.h"

namespace digihead {

/// The probability-grid value for a frame's class at block resolution — the
/// classifier's position prior (feature 16 of BlockFeatures). Grids are
/// accumulated from the training masks with the thesis's weights (safe 1,
/// unsafe 0, unannotated 0.5) and in the Shrink form of GridMode: class c's
/// value at a block is
///     (num_c + k·num_pooled/n_pooled) / (A·(n_c + k))
/// with num = Σ safe + 0.5·unannotated pixel counts, n the frames, A the
/// block's area and k = shrinkFrames (0.5 where nothing was added).
///
/// valuesWithout() is the leave-one-out value a training frame sees: its own
/// mask subtracted, so the classifier never learns to trust a prior that
/// already contains the label it is asked to predict.
class AppearancePrior {
 public:
  AppearancePrior() = default;
  AppearancePrior(cv::Size frame, int block, MovementClassifier::Options classes = {}, double shrinkFrames = 4);

  /// Adds a training mask of class `c`. @throws std::invalid_argument for a size mismatch or a bad mask
  void add(MovementClass c, const cv::Mat& mask);

  /// CV_32FC1 block map (rows × cols of the block layout) for class `c`.
  cv::Mat values(MovementClass c) const;
  /// Same with one added mask (of class `c`) taken out again.
  cv::Mat valuesWithout(MovementClass c, const cv::Mat& mask) const;

  cv::Size frameSize() const { return m_frame; }
  int block() const { return m_block; }
  const MovementClassifier& classifier() const { return m_classifier; }
  std::uint32_t frames() const { return m_pooledFrames; }

 private:
  cv::Mat compute(int classIndex, const cv::Mat* without) const;
  cv::Size m_frame;
  int m_block = 5;
  MovementClassifier m_classifier;
  double m_k = 4;
  cv::Mat m_area;                       // CV_64F block areas
  std::vector<cv::Mat> m_num;           // CV_64F per class index: Σ safe + 0.5·unannotated
  std::vector<std::uint32_t> m_frames;  // per class index
  cv::Mat m_pooledNum;
  std::uint32_t m_pooledFrames = 0;
};

}  // namespace digihead
