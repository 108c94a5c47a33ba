#include "drive/frame_cache.h"

#include <stdexcept>

namespace digihead {

FrameCache::FrameCache(std::unique_ptr<FrameSource> source, std::size_t capacity)
    : m_source(std::move(source)), m_capacity(capacity) {
  if (m_capacity == 0) throw std::invalid_argument("FrameCache capacity must be at least 1");
}

cv::Mat FrameCache::get(int frame, FrameMode mode) {
  std::lock_guard lock(m_mutex);
  const Key key{frame, static_cast<int>(mode)};
  if (auto it = m_entries.find(key); it != m_entries.end()) {
    ++m_stats.hits;
    m_order.splice(m_order.begin(), m_order, it->second.lru);
    return it->second.image;
  }
  ++m_stats.misses;
  // Decode under the lock: the source is not thread-safe, and the GUI asks for one frame at a time.
  cv::Mat image = m_source->read(frame, mode);
  while (m_entries.size() >= m_capacity) {
    m_entries.erase(m_order.back());
    m_order.pop_back();
    ++m_stats.evictions;
  }
  m_order.push_front(key);
  m_entries.emplace(key, Entry{image, m_order.begin()});
  m_stats.resident = m_entries.size();
  m_stats.peakResident = std::max(m_stats.peakResident, m_stats.resident);
  return image;
}

FrameCache::Stats FrameCache::stats() const {
  std::lock_guard lock(m_mutex);
  return m_stats;
}

}  // namespace digihead
