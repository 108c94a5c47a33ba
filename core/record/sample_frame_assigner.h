#pragma once

#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <utility>

namespace digihead {

/// A sample on the recorder's clock, before it has a frame.
struct TimedSample {
  double timeMs = 0;  ///< recorder clock, ms since the recording started
  double lateral = 0;
  std::optional<double> vertical;
};

/// Gives each accelerometer sample the frame recorded at or before it, on one
/// clock: frame k covers [t_k, t_{k+1}). A sample waits until the next frame's
/// time is known (so a frame still being captured cannot be skipped), which
/// makes the assignment exact and the frame numbers non-decreasing. A sample
/// that arrives stamped before the newest frame (it was stamped while that
/// frame was being published) still goes to its own frame, unless rows for a
/// later frame were already written: then it joins that later frame. Samples
/// older than the first frame have no frame and are counted, not written.
/// Thread-safe: the camera thread calls onFrame, the accelerometer thread
/// onSample.
class SampleFrameAssigner {
 public:
  /// Called with each sample and its frame, in time order, under the lock.
  using Sink = std::function<void(int frame, const TimedSample&)>;
  explicit SampleFrameAssigner(Sink sink) : m_sink(std::move(sink)) {}

  /// Frame `frame` was captured at `timeMs`; frame numbers and times increase.
  void onFrame(int frame, double timeMs);
  void onSample(const TimedSample& s);
  /// The recording ended: every waiting sample goes to the last frame.
  void finish();

  std::size_t beforeFirstFrame() const;
  std::size_t assigned() const;

 private:
  void release(double untilMs);  // hands out waiting samples older than untilMs
  void emit(int frame, const TimedSample& s);
  static constexpr std::size_t kHistory = 256;  // recent frames kept for late samples

  mutable std::mutex m_mutex;
  Sink m_sink;
  std::deque<TimedSample> m_waiting;     // samples at or after the last frame's time
  std::deque<std::pair<int, double>> m_recent;  // (frame, time) of the last kHistory frames
  double m_firstFrameTime = 0;
  int m_lastEmitted = -1;
  std::size_t m_before = 0, m_assigned = 0;
};

}  // namespace digihead
