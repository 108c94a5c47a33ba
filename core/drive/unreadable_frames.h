#pragma once

#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "drive/frame_source.h"

namespace digihead {

/// What a batch job does with a frame that the drive lists but that cannot be
/// decoded (UnreadableFrameError): Skip reports it and goes on with the other
/// frames (the default of every CLI command); Fail makes it fatal (`--strict`).
enum class UnreadableFramePolicy { Skip, Fail };

/// One frame a job skipped, with the file and the decoder's complaint.
struct SkippedFrame {
  int frame = 0;
  std::string file;
  std::string reason;
};

/// The policy for unreadable frames plus the list of frames a job skipped
/// under it. Shared by every worker of a job: read() and record() are
/// thread-safe. A frame skipped by several workers is listed once.
class UnreadableFrames {
 public:
  explicit UnreadableFrames(UnreadableFramePolicy policy = UnreadableFramePolicy::Skip) : m_policy(policy) {}
  UnreadableFrames(const UnreadableFrames&) = delete;
  UnreadableFrames& operator=(const UnreadableFrames&) = delete;

  UnreadableFramePolicy policy() const { return m_policy; }

  /// source.read(frame, mode), except that an unreadable frame is recorded and
  /// gives an empty Mat under Skip (it is rethrown under Fail). Other errors,
  /// e.g. a frame absent from the drive, always propagate.
  cv::Mat read(FrameSource& source, int frame, FrameMode mode);
  /// Records `e` under Skip; rethrows it under Fail.
  void handle(const UnreadableFrameError& e);

  /// The skipped frames, ascending by frame number.
  std::vector<SkippedFrame> skipped() const;
  std::size_t count() const;
  bool contains(int frame) const;
  /// One line for a log: "skipped 2 unreadable frames: <file> (frame 5): <reason>; …"
  /// naming at most `maxListed` of them; empty if none was skipped.
  std::string summary(std::size_t maxListed = 5) const;

 private:
  UnreadableFramePolicy m_policy;
  mutable std::mutex m_mutex;
  std::map<int, SkippedFrame> m_frames;
};

}  // namespace digihead
