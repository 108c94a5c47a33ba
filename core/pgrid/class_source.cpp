#include "pgrid/class_source.h"

#include <algorithm>

#include "drive/annotation_store.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/movement_detector.h"

namespace digihead {

FrameShifts loadShifts(const Drive& drive, const std::string& source, const std::vector<int>& frames, const JobControl& job,
                       UnreadableFrames* unreadable) {
  const cv::Size size = drive.openFrames()->frameSize();
  if (source == "annotations") return shiftsFromDots(AnnotationStore(drive.annotationsDir()).readMovement(size), size);
  if (source == "truth") return shiftsFromDots(AnnotationStore(drive.truthDir()).readMovement(size), size);
  const auto names = movementDetectorNames();
  if (std::find(names.begin(), names.end(), source) != names.end() || isCalibratedMethod(source)) {
    // A calibrated detector calibrates on the drive's own hand dots: the ones its grids come from.
    CalibratedMethodOptions opt;
    opt.detection.unreadable = unreadable;
    const std::vector<MovementEstimate> est = frames.empty() ? visualMethodEstimates(drive, source, FrameRange{}, opt, job)
                                                             : visualMethodEstimates(drive, source, frames, opt, job);
    FrameShifts out;
    for (const MovementEstimate& e : est)
      if (e.valid()) out[e.frame] = e.shiftX;
    return out;
  }
  return readDetectionShifts(source, size);
}

}  // namespace digihead
