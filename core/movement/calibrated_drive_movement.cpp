#include "movement/calibrated_drive_movement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "movement/movement_evaluation.h"
#include "drive/annotation_store.h"

namespace digihead {

namespace {

constexpr const char* kSuffix = "-cal";

// The hand dots a calibration learns from: what an annotator gives, never the
// generator's truth (which a real drive does not have).
std::vector<GoldMovement> handDots(const Drive& drive) {
  return loadGoldMovement(drive, GoldMovementSource::Hand, drive.frameSize());
}

// The same, or none when the drive has no annotations/movement.csv.
std::vector<GoldMovement> handDotsIfAny(const Drive& drive) {
  if (!AnnotationStore(drive.annotationsDir()).hasMovement()) return {};
  return handDots(drive);
}

}  // namespace

std::vector<std::string> calibratedMethodNames() {
  std::vector<std::string> names;
  for (const auto& d : movementDetectorNames()) names.push_back(d + kSuffix);
  return names;
}

std::vector<std::string> visualMethodNames() {
  std::vector<std::string> names;
  for (const std::string& d : movementDetectorNames()) {
    names.push_back(d);
    names.push_back(d + kSuffix);
  }
  std::rotate(names.begin(), std::find(names.begin(), names.end(), "klt"), names.end());  // the default first
  names.push_back(kYawMethod);
  return names;
}

bool isCalibratedMethod(const std::string& method) {
  const auto names = calibratedMethodNames();
  return std::find(names.begin(), names.end(), method) != names.end();
}

std::string baseDetectorOf(const std::string& method) {
  if (!isCalibratedMethod(method)) throw std::invalid_argument("'" + method + "' is not a calibrated movement method");
  return method.substr(0, method.size() - std::string(kSuffix).size());
}

std::string detectorOfVisualMethod(const std::string& method) {
  if (method == kYawMethod) return "klt";
  return isCalibratedMethod(method) ? baseDetectorOf(method) : method;
}

std::vector<MovementEstimate> yawOnly(std::vector<MovementEstimate> klt) {
  for (MovementEstimate& e : klt)
    if (e.valid() && std::isfinite(e.rotationShiftX)) e.shiftX = e.rotationShiftX;
  return klt;
}

std::vector<MovementEstimate> calibratedMethodEstimates(const Drive& drive, const std::string& method,
                                                        const std::vector<int>& frames, const CalibratedMethodOptions& o,
                                                        const JobControl& job) {
  const std::string detector = baseDetectorOf(method);
  std::vector<GoldMovement> dots;
  if (!o.calibration) dots = handDotsIfAny(drive);
  // One detection run over the requested frames and the dots together.
  std::vector<int> all = frames;
  for (const auto& g : dots) all.push_back(g.frame);
  const std::vector<MovementEstimate> detected = detectDriveMovement(drive, detector, o.detection, all, job);
  std::unordered_map<int, const MovementEstimate*> byFrame;
  for (const auto& e : detected) byFrame[e.frame] = &e;
  // detectDriveMovement answers every frame asked (kNoEstimate where it cannot).
  auto estimateOf = [&](int f) { return *byFrame.at(f); };

  std::vector<MovementEstimate> out;
  out.reserve(frames.size());
  if (o.calibration) {
    for (int f : frames) out.push_back(o.calibration->apply(estimateOf(f)));
    return out;
  }
  const MovementCalibration whole = MovementCalibration::fit(dots, detected, o.fit);
  // Each dot's frame is scored with the gains of the folds without it.
  CrossValidationOptions cv = o.cv;
  cv.folds = std::max(2, std::min(cv.folds, static_cast<int>(dots.size())));
  std::unordered_map<int, int> foldOfFrame;
  std::vector<MovementCalibration> byFold;
  if (dots.size() >= 2) {
    const std::vector<int> fold = assignFolds(dots.size(), cv);
    for (int k = 0; k < cv.folds; ++k) {
      std::vector<GoldMovement> training;
      for (std::size_t i = 0; i < dots.size(); ++i)
        if (fold[i] != k) training.push_back(dots[i]);
      byFold.push_back(MovementCalibration::fit(training, detected, o.fit));
    }
    for (std::size_t i = 0; i < dots.size(); ++i) foldOfFrame[dots[i].frame] = fold[i];
  }
  for (int f : frames) {
    const auto it = foldOfFrame.find(f);
    const MovementCalibration& c = it == foldOfFrame.end() ? whole : byFold[static_cast<std::size_t>(it->second)];
    out.push_back(c.apply(estimateOf(f)));
  }
  return out;
}

std::vector<MovementEstimate> visualMethodEstimates(const Drive& drive, const std::string& method,
                                                    const std::vector<int>& frames, const CalibratedMethodOptions& o,
                                                    const JobControl& job) {
  if (isCalibratedMethod(method)) return calibratedMethodEstimates(drive, method, frames, o, job);
  if (method == kYawMethod) return yawOnly(detectDriveMovement(drive, "klt", o.detection, frames, job));
  return detectDriveMovement(drive, method, o.detection, frames, job);
}

std::vector<MovementEstimate> visualMethodEstimates(const Drive& drive, const std::string& method, const FrameRange& range,
                                                    const CalibratedMethodOptions& o, const JobControl& job) {
  return visualMethodEstimates(drive, method, drive.openFrames()->presentFrames(range), o, job);
}

MovementCalibration fitMovementCalibration(const std::vector<Drive>& drives, const std::string& detector,
                                           const CalibratedMethodOptions& o, const JobControl& job) {
  // Frame numbers repeat across drives, so each drive's dots are paired with
  // its own estimates under frame numbers made unique by an offset.
  std::vector<GoldMovement> gold;
  std::vector<MovementEstimate> estimates;
  int offset = 0;
  nlohmann::json names = nlohmann::json::array();
  for (const Drive& drive : drives) {
    const std::vector<GoldMovement> dots = handDots(drive);
    std::vector<int> frames;
    for (const auto& g : dots) frames.push_back(g.frame);
    int last = 0;
    for (MovementEstimate e : detectDriveMovement(drive, detector, o.detection, frames, job)) {
      last = std::max(last, e.frame);
      e.frame += offset;
      estimates.push_back(e);
    }
    for (GoldMovement g : dots) {
      last = std::max(last, g.frame);
      g.frame += offset;
      gold.push_back(g);
    }
    offset += last + 1;
    names.push_back(drive.name());
  }
  MovementCalibration c = MovementCalibration::fit(gold, estimates, o.fit);
  c.setProvenance({{"detector", detector}, {"drives", names}, {"gold", "annotations"}});
  return c;
}

}  // namespace digihead
