#include "record/sample_frame_assigner.h"

#include <algorithm>

namespace digihead {

void SampleFrameAssigner::emit(int frame, const TimedSample& s) {
  frame = std::max(frame, m_lastEmitted);
  m_sink(frame, s);
  m_lastEmitted = frame;
  ++m_assigned;
}

void SampleFrameAssigner::release(double untilMs) {
  while (!m_waiting.empty() && m_waiting.front().timeMs < untilMs) {
    emit(m_recent.back().first, m_waiting.front());
    m_waiting.pop_front();
  }
}

void SampleFrameAssigner::onFrame(int frame, double timeMs) {
  std::lock_guard lock(m_mutex);
  if (m_recent.empty()) {
    // Samples older than the first frame belong to no frame.
    while (!m_waiting.empty() && m_waiting.front().timeMs < timeMs) {
      ++m_before;
      m_waiting.pop_front();
    }
    m_firstFrameTime = timeMs;
  } else {
    release(timeMs);
  }
  m_recent.emplace_back(frame, timeMs);
  if (m_recent.size() > kHistory) m_recent.pop_front();
}

void SampleFrameAssigner::onSample(const TimedSample& s) {
  std::lock_guard lock(m_mutex);
  if (m_recent.empty() || s.timeMs >= m_recent.back().second) {
    TimedSample t = s;
    // Keep the waiting samples in time order (a device clock may jitter).
    if (!m_waiting.empty() && t.timeMs < m_waiting.back().timeMs) t.timeMs = m_waiting.back().timeMs;
    m_waiting.push_back(t);
    return;
  }
  if (s.timeMs < m_firstFrameTime) {
    ++m_before;
    return;
  }
  // Older than the newest frame: the last recent frame at or before it.
  auto it = std::upper_bound(m_recent.begin(), m_recent.end(), s.timeMs,
                             [](double t, const std::pair<int, double>& f) { return t < f.second; });
  const int frame = it == m_recent.begin() ? m_recent.front().first : std::prev(it)->first;
  emit(frame, s);
}

void SampleFrameAssigner::finish() {
  std::lock_guard lock(m_mutex);
  if (m_recent.empty()) {
    m_before += m_waiting.size();
    m_waiting.clear();
    return;
  }
  while (!m_waiting.empty()) {
    emit(m_recent.back().first, m_waiting.front());
    m_waiting.pop_front();
  }
}

std::size_t SampleFrameAssigner::beforeFirstFrame() const {
  std::lock_guard lock(m_mutex);
  return m_before;
}

std::size_t SampleFrameAssigner::assigned() const {
  std::lock_guard lock(m_mutex);
  return m_assigned;
}

}  // namespace digihead
