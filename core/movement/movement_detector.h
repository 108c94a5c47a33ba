#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "drive/frame_source.h"
#include "movement/movement_estimate.h"

namespace digihead {

/// Options shared by every visual movement detector. Pixel values are in
/// full-resolution pixels of frame t unless said otherwise.
struct MovementDetectorOptions {
  /// How much smaller the frames handed to estimate() are than the drive's
  /// full-resolution frames: 2 for FrameMode::GrayHalf frames, 1 for full
  /// size. Every shift, position and threshold the detector reports is
  /// multiplied back by this, so callers always see full-resolution pixels.
  double inputScale = 1;
  /// Width of the full-resolution frame the class bands refer to (0: the
  /// input width × inputScale). Only used to size search windows.
  int fullWidth = 0;
  /// Focal length in full-resolution pixels, if known (drive.json
  /// "intrinsics.fx"); 0 = unknown. `klt` uses it to turn each point's shift
  /// into a yaw angle, so points away from the centre (which move further in
  /// a turn) predict the centre's shift correctly; unknown, it treats the
  /// shifts as a plain image translation.
  double focalPx = 0;
  /// Largest horizontal shift searched, as a fraction of the frame width
  /// (the issue asks for a quarter; a little more leaves a margin).
  double maxShiftFraction = 0.3;
  /// Largest vertical shift searched, as a fraction of the frame height.
  double maxShiftYFraction = 0.1;
};

/// One matched point pair, for drawing (GUI) and for tests: `from` in frame
/// t−lag, `to` in frame t, both in full-resolution pixels.
struct MotionVector {
  cv::Point2d from;
  cv::Point2d to;
  bool inlier = false;  ///< kept by the detector's outlier rejection
  cv::Point2d shift() const { return to - from; }
};

/// An estimate together with the vectors it was computed from.
struct MovementDetection {
  MovementEstimate estimate;
  std::vector<MotionVector> vectors;
};

/// The roles a frame will play in the pairs it is prepared for (bit flags):
/// as frame t−lag, as frame t, or both (a drive run uses most frames twice).
enum FrameRole : unsigned { kAsEarlier = 1u << 0, kAsLater = 1u << 1, kAsBoth = kAsEarlier | kAsLater };

/// The per-frame part of a detection (e.g. greyscale, pyramids, corners),
/// made by MovementDetector::prepare() so a frame used in several pairs is
/// worked on once. Opaque: only the detector that made it can use it.
class PreparedFrame {
 public:
  virtual ~PreparedFrame() = default;
};

/// A visual movement detector (thesis 4.6): from frame t−lag and frame t it
/// estimates where the content at the centre of frame t−lag is seen in frame
/// t (MovementEstimate; sign convention there: shiftX = dot_x − centre_x, a
/// left turn gives positive shifts). A detection is a pure function of the two
/// frames and the options — no state is carried between calls, so frames can
/// be processed in any order, alone or in parallel (estimate() is const and
/// thread-safe).
class MovementDetector {
 public:
  virtual ~MovementDetector() = default;

  /// @param earlier frame t−lag, @param later frame t: same size, CV_8UC1 or
  ///        CV_8UC3 (BGR), any size (reduced by options().inputScale).
  /// @throws std::invalid_argument if the frames are empty or differ in size/type
  virtual MovementDetection detect(const cv::Mat& earlier, const cv::Mat& later) const = 0;

  MovementEstimate estimate(const cv::Mat& earlier, const cv::Mat& later) const { return detect(earlier, later).estimate; }

  /// The registered name ("thesis", "klt").
  virtual std::string name() const = 0;
  /// The decoding the detector was designed for (what batch runs should feed it).
  virtual FrameMode preferredFrameMode() const = 0;

  /// The per-frame work of detect() on `frame`, for the given FrameRole bits
  /// (a frame prepared only kAsEarlier must not be passed as `later`, and vice
  /// versa). The default keeps the frame itself. Thread-safe, like detect().
  /// @throws std::invalid_argument if the frame is empty or not 8-bit grey/BGR
  virtual std::unique_ptr<const PreparedFrame> prepare(const cv::Mat& frame, unsigned roles = kAsBoth) const;
  /// The same, for a frame whose predecessor in the drive (frame − 1) was
  /// prepared as `previous` (null: none, or unreadable): a detector that
  /// tracks through the frames between t−lag and t (tracksThroughFrames())
  /// works out here how the view moved in that one-frame step, once per
  /// frame however many pairs it serves in. Others ignore `previous`.
  virtual std::unique_ptr<const PreparedFrame> prepareAfter(const cv::Mat& frame, const PreparedFrame* previous) const {
    (void)previous;
    return prepare(frame, kAsBoth);
  }
  /// Whether detectPreparedChain() uses the frames between t−lag and t. If
  /// so, a drive run prepares every frame t−lag … t with prepareAfter() and
  /// the detection stays a pure function of those frames.
  virtual bool tracksThroughFrames() const { return false; }
  /// The detection of the pair (chain.front() = frame t−lag, chain.back() =
  /// frame t) from the prepared frames t−lag … t in order (prepareAfter(),
  /// each after the one before it); an entry in between may be null (a
  /// missing or unreadable frame): the detector then does without the chain.
  /// The default is detectPrepared() of the two ends.
  /// @throws std::invalid_argument if an end is null or the chain is shorter than 2
  virtual MovementDetection detectPreparedChain(std::span<const PreparedFrame* const> chain) const;
  /// Bit for bit the result of detect() on the two frames the arguments were
  /// prepared from (by this detector).
  /// @throws std::invalid_argument if the frames differ in size or type
  virtual MovementDetection detectPrepared(const PreparedFrame& earlier, const PreparedFrame& later) const;
  MovementEstimate estimatePrepared(const PreparedFrame& earlier, const PreparedFrame& later) const {
    return detectPrepared(earlier, later).estimate;
  }
  const MovementDetectorOptions& options() const { return m_options; }

 protected:
  explicit MovementDetector(MovementDetectorOptions o) : m_options(o) {}
  /// Checks the pair; throws std::invalid_argument naming the problem.
  static void checkPair(const cv::Mat& earlier, const cv::Mat& later);
  /// The checks of checkPair() that concern one frame.
  static void checkFrame(const cv::Mat& frame);
  MovementDetectorOptions m_options;
};

/// Names accepted by createMovementDetector(), in a stable order.
std::vector<std::string> movementDetectorNames();

/// Default options for `name` as batch runs use them (e.g. `klt` on
/// half-size greyscale frames: inputScale 2).
MovementDetectorOptions defaultMovementDetectorOptions(const std::string& name);

/// The detector called `name` ("thesis" or "klt").
/// @throws std::invalid_argument for an unknown name (the message lists the known ones)
std::unique_ptr<MovementDetector> createMovementDetector(const std::string& name, const MovementDetectorOptions& options);

}  // namespace digihead
