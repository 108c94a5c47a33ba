#pragma once

#include <QHash>
#include <QImage>
#include <QObject>
#include <QString>
#include <condition_variable>
#include <deque>
#include <list>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "drive/frame_source.h"

namespace digihead {

/// Decodes a drive's frames off the GUI thread (one worker thread with its own
/// clone of the FrameSource) into a small LRU cache of display-ready QImages.
///
/// The GUI asks with request(): the frames it needs now first, then the ones a
/// step is likely to need next (prefetch). A new request replaces every queued
/// one — when the user steps on, decodes for frames no longer wanted are
/// dropped before they start (the one being decoded finishes and is cached).
/// frameReady() / frameFailed() arrive on the GUI thread.
class FrameLoader : public QObject {
  Q_OBJECT
 public:
  /// @param capacity decoded frames kept (640×480 colour ≈ 0.9 MB each)
  explicit FrameLoader(std::size_t capacity, QObject* parent = nullptr);
  ~FrameLoader() override;

  /// Reads frames from a clone of `source` from now on; clears cache and queue.
  void setSource(const FrameSource& source);
  /// Forgets the source (no decoding until the next setSource()).
  void clear();

  /// The decoded frame if it is cached (marks it recently used), else a null image.
  QImage cached(int frame);
  bool isCached(int frame) const { return m_images.contains(frame); }
  /// Why the last decode of `frame` failed, or empty.
  QString error(int frame) const { return m_errors.value(frame); }

  /// Queues decodes: `needed` first (in order), then `prefetch`. Frames already
  /// cached are skipped. Replaces everything still queued.
  void request(const std::vector<int>& needed, const std::vector<int>& prefetch = {});
  /// Nothing queued or being decoded.
  bool idle() const;
  /// Decodes done / requests dropped as stale since setSource() (for measurements and tests).
  int decodedCount() const { return m_decoded; }
  int droppedCount() const;

 signals:
  void frameReady(int frame);
  void frameFailed(int frame, const QString& message);

 private:
  struct Task {
    int frame = 0;
    int generation = 0;
  };
  void run();
  void deliver(int generation, int frame, const QImage& image, const QString& error);

  std::size_t m_capacity;
  // GUI-thread state.
  QHash<int, QImage> m_images;
  std::list<int> m_lru;  // front = most recent
  QHash<int, QString> m_errors;
  int m_decoded = 0;

  // Shared with the worker (under m_mutex).
  mutable std::mutex m_mutex;
  std::condition_variable m_wake;
  std::shared_ptr<FrameSource> m_source;  // shared: the worker keeps the one it decodes with
  std::deque<Task> m_queue;
  int m_generation = 0;
  bool m_busy = false;
  bool m_stop = false;
  int m_dropped = 0;
  std::thread m_worker;  // last: starts after, and is joined before, the state above
};

}  // namespace digihead
