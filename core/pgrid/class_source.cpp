#include "pgrid/class_source.h"

#include <algorithm>
#include <stdexcept>

#include "common/error.h"
#include "drive/annotation_store.h"
#include "movement/calibrated_drive_movement.h"

namespace digihead {

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};

FrameShifts dotShifts(const Drive& drive, const std::filesystem::path& folder, const char* what) {
  const AnnotationStore store(folder);
  if (!store.hasMovement())
    throw InputError(store.movementPath().string(), "", std::string("the drive has no ") + what +
                                                            " movement dots to class its frames by");
  const cv::Size size = drive.frameSize();
  return shiftsFromDots(store.readMovement(size), size);
}

}  // namespace

ClassSource parseClassSource(const std::string& text) {
  if (text == "annotations") return HandDots{};
  if (text == "truth") return TruthDots{};
  const std::vector<std::string> methods = visualMethodNames();
  if (std::find(methods.begin(), methods.end(), text) != methods.end()) return VisualMethod{text};
  std::error_code ec;
  if (text.find_first_of("/.") != std::string::npos || std::filesystem::exists(text, ec)) return DetectionFile{text};
  std::string known;
  for (const std::string& n : classSourceNames()) known += n + ", ";
  throw std::invalid_argument("unknown class source '" + text + "' (known: " + known + "or a detection CSV file)");
}

std::string classSourceName(const ClassSource& source) {
  return std::visit(Overloaded{[](const HandDots&) { return std::string("annotations"); },
                               [](const TruthDots&) { return std::string("truth"); },
                               [](const VisualMethod& m) { return m.name; },
                               [](const DetectionFile& f) { return f.csv.string(); }},
                    source);
}

std::vector<std::string> classSourceNames() {
  std::vector<std::string> names = visualMethodNames();
  names.push_back("annotations");
  names.push_back("truth");
  return names;
}

FrameShifts loadShifts(const Drive& drive, const ClassSource& source, const std::vector<int>& frames, const JobControl& job,
                       UnreadableFrames* unreadable) {
  return std::visit(
      Overloaded{[&](const HandDots&) { return dotShifts(drive, drive.annotationsDir(), "hand"); },
                 [&](const TruthDots&) { return dotShifts(drive, drive.truthDir(), "truth"); },
                 [&](const VisualMethod& m) {
                   // A calibrated method calibrates on the drive's own hand dots: the ones its grids come from.
                   CalibratedMethodOptions opt;
                   opt.detection.unreadable = unreadable;
                   const std::vector<MovementEstimate> est =
                       frames.empty() ? visualMethodEstimates(drive, m.name, FrameRange{}, opt, job)
                                      : visualMethodEstimates(drive, m.name, frames, opt, job);
                   FrameShifts out;
                   for (const MovementEstimate& e : est)
                     if (e.valid()) out[e.frame] = e.shiftX;
                   return out;
                 },
                 [&](const DetectionFile& f) { return readDetectionShifts(f.csv, drive.frameSize()); }},
      source);
}

FrameShifts handDotShifts(const Drive& drive) {
  const AnnotationStore store(drive.annotationsDir());
  if (!store.hasMovement()) return {};
  const cv::Size size = drive.frameSize();
  return shiftsFromDots(store.readMovement(size), size);
}

MaskSource parseMaskSource(const std::string& text) {
  if (text == "annotations") return MaskSource::Hand;
  if (text == "truth") return MaskSource::Truth;
  throw std::invalid_argument("masks come from annotations or truth, not '" + text + "'");
}

std::string maskSourceName(MaskSource source) { return source == MaskSource::Hand ? "annotations" : "truth"; }

std::filesystem::path maskFolder(const Drive& drive, MaskSource source) {
  return source == MaskSource::Hand ? drive.annotationsDir() : drive.truthDir();
}

}  // namespace digihead
