#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core/mat.hpp>

#include "appearance/appearance_model.h"
#include "common/progress.h"
#include "drive/drive.h"
#include "pgrid/frame_classes.h"
#include "pgrid/probability_grid.h"

namespace digihead {

/// Which confidence annotates a frame:
///  - Grid: the probability grid's value alone (the existing grid path; not handled here);
///  - Classifier: the appearance model's confidence;
///  - Combined: the mean of the classifier's confidence and the grid value
///    (the classifier alone where the grid has no value).
enum class Annotator { Grid, Classifier, Combined };
std::string annotatorName(Annotator a);
/// @throws std::invalid_argument for anything but "grid", "classifier", "combined"
Annotator annotatorFromName(const std::string& name);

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

/// Annotates one CV_8UC3 frame of class `cls`. For Combined, `gridValues` is
/// the grid's block map (CV_32FC1 of the model's block layout, NaN = none);
/// when empty the model's own class prior is used. Without `confidenceImage`
/// the result's confidenceImage is left empty (a batch run that writes no
/// confidence PNGs saves expanding it).
/// @throws std::invalid_argument for Annotator::Grid or a bad frame / grid map
AppearanceFrameAnnotation annotateFrame(const AppearanceModel& model, const cv::Mat& bgr, MovementClass cls,
                                        const ThresholdRule& rule, Annotator annotator = Annotator::Classifier,
                                        const cv::Mat& gridValues = {}, bool confidenceImage = true);

struct AppearanceDriveOptions {
  double threshold = 0.9;           ///< ThresholdRule
  Annotator annotator = Annotator::Classifier;
  bool confidence = false;          ///< also write OUT/confidence/NNNNNN.png
  bool overlay = false;             ///< also write OUT/overlay/NNNNNN.jpg (as annotateDrive: safe blue, unsafe red)
  /// zlib level of the PNGs, or −1: OpenCV's fast default (SUB row filter,
  /// level 1, RLE strategy), measured 2.3× faster than an explicit level 1
  /// (which turns on libpng's adaptive filtering) and a little smaller for
  /// these masks; either way the decoded pixels are the same.
  int pngCompression = -1;
  int workers = 0;                  ///< 0 = all cores
};

struct AppearanceDriveResult {
  std::size_t frames = 0;
  std::size_t framesWithoutClass = 0;  ///< no shift: class Center used (as the grid path does)
  double seconds = 0;
};

/// Auto-annotates every present frame of a drive with the model: writes
/// OUT/regions/NNNNNN.png (0/1/2) and, if asked, OUT/confidence/NNNNNN.png and OUT/overlay/NNNNNN.jpg,
/// the same layout and files as annotateDrive() (pgrid/drive_annotation.h).
/// A frame's class comes from `shifts` (classified with the model's class
/// bands). Frames run in parallel, one per worker, streamed; files are
/// written atomically (deferred durability, one syncOutputs() at the end).
/// @throws std::invalid_argument if the drive's frame size does not fit the
///         model; InputError for a bad frame; JobCancelled
AppearanceDriveResult annotateDriveWithAppearance(const Drive& drive, const AppearanceModel& model, const FrameShifts& shifts,
                                                  const std::filesystem::path& out, const AppearanceDriveOptions& options,
                                                  const JobControl& job = {});

}  // namespace digihead
