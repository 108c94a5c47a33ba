#include "jobs/frame_loader.h"

#include <QMetaObject>
#include <algorithm>

#include "views/image_convert.h"

namespace digihead {

FrameLoader::FrameLoader(std::size_t capacity, QObject* parent)
    : QObject(parent), m_capacity(std::max<std::size_t>(capacity, 4)), m_worker([this] { run(); }) {}

FrameLoader::~FrameLoader() {
  {
    std::lock_guard lock(m_mutex);
    m_stop = true;
    m_queue.clear();
  }
  m_wake.notify_all();
  m_worker.join();
}

void FrameLoader::setSource(const FrameSource& source) {
  std::shared_ptr<FrameSource> clone = source.clone();
  {
    std::lock_guard lock(m_mutex);
    m_source = std::move(clone);
    m_queue.clear();
    ++m_generation;
    m_dropped = 0;
  }
  m_images.clear();
  m_lru.clear();
  m_errors.clear();
  m_decoded = 0;
}

void FrameLoader::clear() {
  {
    std::lock_guard lock(m_mutex);
    m_source.reset();
    m_queue.clear();
    ++m_generation;
  }
  m_images.clear();
  m_lru.clear();
  m_errors.clear();
}

QImage FrameLoader::cached(int frame) {
  auto it = m_images.constFind(frame);
  if (it == m_images.constEnd()) return {};
  m_lru.remove(frame);
  m_lru.push_front(frame);
  return *it;
}

void FrameLoader::request(const std::vector<int>& needed, const std::vector<int>& prefetch) {
  std::lock_guard lock(m_mutex);
  m_dropped += static_cast<int>(m_queue.size());
  m_queue.clear();
  if (!m_source) return;
  const int generation = m_generation;
  auto add = [&](int f) {
    if (!m_source->has(f) || m_images.contains(f) || m_errors.contains(f)) return;
    if (std::any_of(m_queue.begin(), m_queue.end(), [f](const Task& t) { return t.frame == f; })) return;
    m_queue.push_back({f, generation});
  };
  for (int f : needed) add(f);
  for (int f : prefetch) add(f);
  // A frame already cached counts as dropped work only if it was queued before.
  m_wake.notify_one();
}

bool FrameLoader::idle() const {
  std::lock_guard lock(m_mutex);
  return m_queue.empty() && !m_busy;
}

int FrameLoader::droppedCount() const {
  std::lock_guard lock(m_mutex);
  return m_dropped;
}

void FrameLoader::run() {
  for (;;) {
    Task task;
    std::shared_ptr<FrameSource> source;
    {
      std::unique_lock lock(m_mutex);
      m_busy = false;
      m_wake.wait(lock, [this] { return m_stop || !m_queue.empty(); });
      if (m_stop) return;
      task = m_queue.front();
      m_queue.pop_front();
      source = m_source;
      m_busy = true;
    }
    QImage image;
    QString error;
    try {
      image = toQImage(source->read(task.frame, FrameMode::Color));
    } catch (const std::exception& e) {
      error = QString::fromLocal8Bit(e.what());
    }
    // Queued to the GUI thread; dropped by Qt if this object is gone by then.
    QMetaObject::invokeMethod(
        this, [this, generation = task.generation, frame = task.frame, image, error] { deliver(generation, frame, image, error); },
        Qt::QueuedConnection);
  }
}

void FrameLoader::deliver(int generation, int frame, const QImage& image, const QString& error) {
  {
    std::lock_guard lock(m_mutex);
    if (generation != m_generation) return;  // decoded from a drive no longer open
  }
  if (!error.isEmpty()) {
    m_errors.insert(frame, error);
    emit frameFailed(frame, error);
    return;
  }
  ++m_decoded;
  m_images.insert(frame, image);
  m_lru.remove(frame);
  m_lru.push_front(frame);
  while (m_lru.size() > m_capacity) {
    m_images.remove(m_lru.back());
    m_lru.pop_back();
  }
  emit frameReady(frame);
}

}  // namespace digihead
