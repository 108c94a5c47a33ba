#pragma once

#include <opencv2/core/mat.hpp>

#include "appearance/appearance_model.h"
#include "pgrid/frame_classes.h"
#include "pgrid/probability_grid.h"

namespace digihead {

/// How the model's confidence is used: alone, or with the frame class's grid
/// value (the `combined` annotator: the model's fitted stack of the two when
/// it is calibrated, else their mean; AppearanceCalibration).
enum class ConfidenceBlend { ClassifierOnly, MeanWithGrid };

/// Block classes of a confidence block map (CV_32FC1, values in [0, 1]) by
/// the grids' rule: the confidence is rounded to millionths and classified
/// exactly as a grid value (ThresholdRule: ≥ T safe, ≤ 1 − T unsafe, else
/// unsure). Result CV_8UC1 RegionLabel values (unsure = 0). NaN is unsure.
cv::Mat classifyConfidence(const cv::Mat& confidence, const ThresholdRule& rule);

/// A block map (any 1-channel type) expanded to frame pixels: each block's
/// value over its b×b pixels, partial blocks at the right/bottom edge clipped.
cv::Mat expandBlocks(const cv::Mat& blocks, const CellLayout& layout);

/// One frame annotated by the appearance model.
struct AppearanceFrameAnnotation {
  cv::Mat confidence;       ///< CV_32FC1 block map, P(safe) in [0, 1]
  cv::Mat mask;             ///< CV_8UC1 frame-size RegionLabel mask (0 unsure, 1 safe, 2 unsafe)
  cv::Mat confidenceImage;  ///< CV_8UC1 frame-size round(255·confidence), 255 = safe (as the grid path's)
};

/// Annotates one CV_8UC3 frame of class `cls`. For MeanWithGrid, `gridValues` is
/// the grid's block map (CV_32FC1 of the model's block layout, NaN = none);
/// when empty the model's own class prior is used. Without `confidenceImage`
/// the result's confidenceImage is left empty (a batch run that writes no
/// confidence PNGs saves expanding it).
/// @throws std::invalid_argument for a bad frame / grid map
AppearanceFrameAnnotation annotateFrame(const AppearanceModel& model, const cv::Mat& bgr, MovementClass cls,
                                        const ThresholdRule& rule, ConfidenceBlend blend = ConfidenceBlend::ClassifierOnly,
                                        const cv::Mat& gridValues = {}, bool confidenceImage = true);

}  // namespace digihead
