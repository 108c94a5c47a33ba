#include "movement/movement_detector.h"

#include <stdexcept>
#include <utility>

#include "movement/klt_detector.h"
#include "movement/thesis_point_detector.h"

namespace digihead {

void MovementDetector::checkPair(const cv::Mat& earlier, const cv::Mat& later) {
  if (earlier.empty() || later.empty()) throw std::invalid_argument("movement detector: empty frame");
  if (earlier.size() != later.size() || earlier.type() != later.type())
    throw std::invalid_argument("movement detector: the two frames differ in size or type");
  checkFrame(earlier);
}

void MovementDetector::checkFrame(const cv::Mat& frame) {
  if (frame.empty()) throw std::invalid_argument("movement detector: empty frame");
  if (frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3))
    throw std::invalid_argument("movement detector: frames must be 8-bit greyscale or BGR");
}

namespace {

// The default preparation: the frame itself, for detect().
class RawPreparedFrame final : public PreparedFrame {
 public:
  explicit RawPreparedFrame(cv::Mat frame) : m_frame(std::move(frame)) {}
  const cv::Mat& frame() const { return m_frame; }

 private:
  cv::Mat m_frame;
};

const cv::Mat& rawFrame(const PreparedFrame& p) {
  const auto* raw = dynamic_cast<const RawPreparedFrame*>(&p);
  if (!raw) throw std::invalid_argument("movement detector: frame prepared by another detector");
  return raw->frame();
}

}  // namespace

std::unique_ptr<const PreparedFrame> MovementDetector::prepare(const cv::Mat& frame, unsigned /*roles*/) const {
  checkFrame(frame);
  return std::make_unique<RawPreparedFrame>(frame);
}

MovementDetection MovementDetector::detectPrepared(const PreparedFrame& earlier, const PreparedFrame& later) const {
  return detect(rawFrame(earlier), rawFrame(later));
}

MovementDetection MovementDetector::detectPreparedChain(std::span<const PreparedFrame* const> chain) const {
  if (chain.size() < 2 || !chain.front() || !chain.back())
    throw std::invalid_argument("movement detector: a chain needs its two end frames");
  return detectPrepared(*chain.front(), *chain.back());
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
