#include "movement/movement_detector.h"

#include <stdexcept>

#include "movement/klt_detector.h"
#include "movement/thesis_point_detector.h"

namespace digihead {

void MovementDetector::checkPair(const cv::Mat& earlier, const cv::Mat& later) {
  if (earlier.empty() || later.empty()) throw std::invalid_argument("movement detector: empty frame");
  if (earlier.size() != later.size() || earlier.type() != later.type())
    throw std::invalid_argument("movement detector: the two frames differ in size or type");
  if (earlier.depth() != CV_8U || (earlier.channels() != 1 && earlier.channels() != 3))
    throw std::invalid_argument("movement detector: frames must be 8-bit greyscale or BGR");
}

std::vector<std::string> movementDetectorNames() { return {"thesis", "klt"}; }

MovementDetectorOptions defaultMovementDetectorOptions(const std::string& name) {
  MovementDetectorOptions o;
  if (name == "klt") o.inputScale = 2;  // fed FrameMode::GrayHalf
  return o;
}

std::unique_ptr<MovementDetector> createMovementDetector(const std::string& name, const MovementDetectorOptions& options) {
  if (!(options.inputScale > 0)) throw std::invalid_argument("movement detector: inputScale must be positive");
  if (name == "thesis") return std::make_unique<ThesisPointDetector>(options);
  if (name == "klt") return std::make_unique<KltDetector>(options);
  std::string known;
  for (const auto& n : movementDetectorNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown movement method '" + name + "' (known: " + known + ")");
}

}  // namespace digihead
