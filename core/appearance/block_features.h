#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>

#include "appearance/feature_set.h"
#include "pgrid/probability_grid.h"

namespace digihead {

/// Appearance features of every block of a frame (Crayons-style: box sums
/// from integral images, O(1) per block and scale).
///
/// Blocks tile the frame like grid cells (CellLayout: b×b pixels, the last
/// column/row partial). Windows are the block's pixel rectangle grown by ρ
/// blocks on every side and clipped to the frame. Features of a block, in order:
///   0–2   CIE L*a*b* means (OpenCV 8-bit scaling) over the block     (ρ = 0)
///   3–5   same over the window ρ = 2 (5 blocks wide)
///   6–8   same over the window ρ = 6 (13 blocks wide)
///   9     grey standard deviation over the block
///   10    grey standard deviation over the window ρ = 2
///   11–13 gradient energy mean over ρ = 0, 2, 6, where gradient energy is
///         min(255, (|Sobel_x| + |Sobel_y|) / 8) of the grey image (3×3 Sobel)
///   14    block centre x / frame width, 15 block centre y / frame height
///   16    the prior: the probability grid's value for the frame's class at
///         this block (0.5 where the grid has none)
/// Other sets (finer and wider colour windows, L* deviation, edge
/// orientation): compute(…, FeatureSet).
class BlockFeatures {
 public:
  static constexpr int kCount = 17;  ///< columns of the classic set (FeatureSet::classic(), its names)

  /// @param bgr    CV_8UC3 frame
  /// @param block  block size in pixels (1–64)
  /// @param prior  CV_32FC1 block map (layout rows × cols) or empty (all 0.5)
  /// @return CV_32FC1, one row per block (row-major over the block layout), kCount columns
  /// @throws std::invalid_argument for a bad type, block size or prior size
  static cv::Mat compute(const cv::Mat& bgr, int block, const cv::Mat& prior = {});
  /// The columns of `set`, in its order (FeatureSet documents each); the
  /// classic set gives exactly compute(bgr, block, prior). Only the sums and
  /// windows the set reads are taken.
  static cv::Mat compute(const cv::Mat& bgr, int block, const cv::Mat& prior, const FeatureSet& set);

  /// The per-pixel images the features sum (exposed for tests): L*a*b*
  /// (CV_8UC3), grey (CV_8UC1) and gradient energy (CV_8UC1).
  struct Channels {
    cv::Mat lab, grey, gradient;
  };
  static Channels channels(const cv::Mat& bgr);
  /// The orientation channels: |Sobel_x| / 4 and |Sobel_y| / 4 of the grey image (CV_8UC1, rounded).
  static void orientation(const cv::Mat& grey, cv::Mat& gradX, cv::Mat& gradY);

  /// The window of radius ρ blocks around block (bx, by), clipped to the frame.
  static cv::Rect window(const CellLayout& layout, int bx, int by, int rho);
};

}  // namespace digihead
