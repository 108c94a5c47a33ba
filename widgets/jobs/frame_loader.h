#pragma once

#include <QHash>
#include <QImage>
#include <QObject>
#include <QPointer>
#include <QString>
#include <list>
#include <memory>
#include <vector>

#include "drive/frame_source.h"

namespace digihead {

class JobRunner;

/// Decodes a drive's frames off the GUI thread (a JobRunner lane, with its
/// own clone of the FrameSource) into a small LRU cache of display-ready QImages.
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
  FrameLoader(JobRunner* jobs, std::size_t capacity, QObject* parent = nullptr);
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
  /// Nothing queued, being decoded or waiting to be delivered.
  bool idle() const;
  /// Decodes done / requests dropped as stale since setSource() (for measurements and tests).
  int decodedCount() const { return m_decoded; }
  int droppedCount() const { return m_dropped; }

 signals:
  void frameReady(int frame);
  void frameFailed(int frame, const QString& message);

 private:
  void deliver(int frame, const QImage& image, const QString& error);

  QPointer<JobRunner> m_jobs;  // the window may delete its runner before the loader
  int m_lane = 0;
  std::size_t m_capacity;
  std::shared_ptr<FrameSource> m_source;  // used by the lane's worker only, one decode at a time
  QHash<int, QImage> m_images;
  std::list<int> m_lru;  // front = most recent
  QHash<int, QString> m_errors;
  int m_decoded = 0;
  int m_dropped = 0;
};

}  // namespace digihead
