#pragma once

#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

#include "appearance/appearance_model.h"
#include "drive/camera_geometry.h"
#include "movement/movement_classifier.h"
#include "pgrid/pgrid_set.h"
#include "pgrid/probability_grid.h"

namespace digihead {

/// Which confidence annotates a frame:
///  - Grid: the frame's class's Probability Grid (thesis 5.2);
///  - Classifier: the appearance model's confidence;
///  - Combined: the mean of the classifier's confidence and the grid value
///    (the classifier alone where the grid has no value).
enum class Annotator { Grid, Classifier, Combined };
std::string annotatorName(Annotator a);
/// @throws std::invalid_argument for anything but "grid", "classifier", "combined"
Annotator annotatorFromName(const std::string& name);

/// One frame's automatic annotation, at the frame's size.
struct FrameAnnotation {
  cv::Mat mask;        ///< CV_8UC1 RegionLabel: 0 unsure, 1 safe, 2 unsafe
  cv::Mat confidence;  ///< CV_8UC1 round(255 · P(safe)); empty unless asked for
};

/// What auto-annotates a frame from its pixels and its movement class — the
/// one interface every whole-drive path (annotateDrive(), the workbench)
/// calls, whichever annotator it is.
class FrameAnnotator {
 public:
  virtual ~FrameAnnotator() = default;

  virtual Annotator kind() const = 0;
  /// The class bands a frame's shift is classified with (the grids' or the model's).
  virtual const MovementClassifier& classifier() const = 0;
  /// False when the annotation depends on the class alone (the grids): a
  /// drive loop then annotates each class once and decodes no frame for it.
  virtual bool readsPixels() const = 0;
  /// @throws std::invalid_argument, naming both sizes, when frames of `size` do not fit
  virtual void checkFrameSize(cv::Size size) const = 0;
  /// Thread-safe. `bgr` is a CV_8UC3 frame of a size that fits (it may be
  /// empty when !readsPixels()).
  virtual FrameAnnotation annotate(const cv::Mat& bgr, MovementClass cls, bool withConfidence) const = 0;
};

struct GridAnnotatorOptions {
  int cell = 5;            ///< cell size in pixels
  double threshold = 0.9;  ///< ThresholdRule
  GridWeights weights;
};
/// The grids' annotator: each class's grid, thresholded (thesis 5.2); its
/// masks are worked out once per class when it is made.
/// @throws std::invalid_argument for an empty set, a bad cell size or threshold
std::unique_ptr<FrameAnnotator> makeGridAnnotator(const PGridSet& set, const GridAnnotatorOptions& options = {});

/// The appearance model's annotator (`kind` Classifier or Combined).
/// @throws std::invalid_argument for an untrained model, Annotator::Grid or a bad threshold
std::unique_ptr<FrameAnnotator> makeAppearanceAnnotator(AppearanceModel model, Annotator kind, double threshold);

/// `inner` (trained on the camera `alignment.reference()`) annotating the
/// frames of the camera `alignment.drive()`: each frame is resampled into the
/// reference geometry (FrameAlignment::frameToReference()), annotated there
/// unchanged, and its mask and confidence mapped back to the drive's frame
/// size; drive pixels outside the reference frame are unsure (mask 0,
/// confidence 128 = P(safe) 0.5). An annotator that reads no pixels (the
/// grids) has its per-class annotations mapped once, when it is made. The one
/// place a grid set or model meets another camera.
/// @throws std::invalid_argument when `inner` does not fit the reference frame size
std::unique_ptr<FrameAnnotator> makeAlignedAnnotator(std::unique_ptr<FrameAnnotator> inner, const FrameAlignment& alignment);

}  // namespace digihead
