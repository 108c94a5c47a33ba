#pragma once

#include <cstddef>
#include <list>
#include <map>
#include <memory>
#include <mutex>

#include <opencv2/core/mat.hpp>

#include "drive/frame_source.h"

namespace digihead {

/// A least-recently-used cache of decoded frames in front of a FrameSource,
/// for the GUI (scrubbing back and forth re-reads the same frames). Holds at
/// most `capacity` frames; its counters let tests check that a walk over a
/// long drive never keeps more than that resident. Thread-safe.
class FrameCache {
 public:
  struct Stats {
    std::size_t hits = 0;
    std::size_t misses = 0;
    std::size_t evictions = 0;
    std::size_t resident = 0;      ///< frames held now
    std::size_t peakResident = 0;  ///< most frames ever held at once
  };

  FrameCache(std::unique_ptr<FrameSource> source, std::size_t capacity);

  /// The frame, decoded on a miss. Errors from the source propagate.
  cv::Mat get(int frame, FrameMode mode);
  Stats stats() const;
  std::size_t capacity() const { return m_capacity; }
  const FrameSource& source() const { return *m_source; }

 private:
  using Key = std::pair<int, int>;  // frame, mode
  struct Entry {
    cv::Mat image;
    std::list<Key>::iterator lru;
  };
  std::unique_ptr<FrameSource> m_source;
  std::size_t m_capacity;
  mutable std::mutex m_mutex;
  std::list<Key> m_order;  // front = most recent
  std::map<Key, Entry> m_entries;
  Stats m_stats;
};

}  // namespace digihead
