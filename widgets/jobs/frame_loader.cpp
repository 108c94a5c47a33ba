#include "jobs/frame_loader.h"

#include <algorithm>

#include "jobs/job_runner.h"
#include "views/image_convert.h"

namespace digihead {

FrameLoader::FrameLoader(JobRunner* jobs, std::size_t capacity, QObject* parent)
    : QObject(parent), m_jobs(jobs), m_capacity(std::max<std::size_t>(capacity, 4)) {
  if (m_jobs) m_lane = m_jobs->addLane(QStringLiteral("frame decoding"));
}

FrameLoader::~FrameLoader() {
  if (m_jobs) m_jobs->removeLane(m_lane);
}

void FrameLoader::setSource(const FrameSource& source) {
  // Decodes of the previous source are dropped, the one running included.
  if (m_jobs) m_jobs->cancelLane(m_lane);
  m_source = source.clone();
  m_dropped = 0;
  m_images.clear();
  m_lru.clear();
  m_errors.clear();
  m_decoded = 0;
}

void FrameLoader::clear() {
  if (m_jobs) m_jobs->cancelLane(m_lane);
  m_source.reset();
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
  if (!m_jobs) return;
  // The decode running finishes and is cached: it is the frame wanted next as often as not.
  m_dropped += m_jobs->dropQueued(m_lane);
  if (!m_source) return;
  std::vector<int> queued;
  auto add = [&](int f) {
    if (!m_source->has(f) || m_images.contains(f) || m_errors.contains(f)) return;
    if (std::find(queued.begin(), queued.end(), f) != queued.end()) return;
    queued.push_back(f);
    m_jobs->enqueue(
        m_lane,
        [source = m_source, f](const JobControl&) { return QVariant::fromValue(toQImage(source->read(f, FrameMode::Color))); },
        [this, f](const JobResult& r) {
          if (r.outcome == JobResult::Outcome::Cancelled) return;
          deliver(f, r.value.value<QImage>(), r.outcome == JobResult::Outcome::Failed ? r.error : QString());
        });
  };
  for (int f : needed) add(f);
  for (int f : prefetch) add(f);
}

bool FrameLoader::idle() const { return !m_jobs || m_jobs->laneIdle(m_lane); }

void FrameLoader::deliver(int frame, const QImage& image, const QString& error) {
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
