#include "jobs/suggestion_loader.h"

#include <QMetaObject>

#include "jobs/thread_priority.h"
#include "movement/drive_movement_detection.h"

namespace digihead {

struct SuggestionLoader::Context {
  Drive drive;
  std::string method;
  std::unique_ptr<FrameSource> frames;  // used by the worker only
  int generation = 0;
};

SuggestionLoader::SuggestionLoader(QObject* parent) : QObject(parent), m_worker([this] { run(); }) {}

SuggestionLoader::~SuggestionLoader() {
  {
    std::lock_guard lock(m_mutex);
    m_stop = true;
    m_wanted.reset();
  }
  m_wake.notify_all();
  m_worker.join();
}

void SuggestionLoader::setDrive(const Drive& drive, const FrameSource& frames, const std::string& method) {
  auto context = std::make_shared<Context>(Context{drive, method, frames.clone(), 0});
  std::lock_guard lock(m_mutex);
  context->generation = ++m_generation;
  m_context = std::move(context);
  m_wanted.reset();
}

void SuggestionLoader::clear() {
  std::lock_guard lock(m_mutex);
  ++m_generation;
  m_context.reset();
  m_wanted.reset();
}

void SuggestionLoader::request(int frame) {
  {
    std::lock_guard lock(m_mutex);
    if (!m_context) return;
    m_wanted = frame;
  }
  m_wake.notify_one();
}

bool SuggestionLoader::idle() const {
  std::lock_guard lock(m_mutex);
  return !m_wanted && !m_busy;
}

std::string SuggestionLoader::method() const {
  std::lock_guard lock(m_mutex);
  return m_context ? m_context->method : std::string();
}

void SuggestionLoader::run() {
  lowerThisThreadsPriority(2);  // behind the GUI and the frame decoder, ahead of batch jobs
  for (;;) {
    int frame = 0;
    std::shared_ptr<Context> context;
    {
      std::unique_lock lock(m_mutex);
      m_busy = false;
      m_wake.wait(lock, [this] { return m_stop || m_wanted; });
      if (m_stop) return;
      frame = *m_wanted;
      m_wanted.reset();
      context = m_context;
      m_busy = true;
    }
    if (!context) continue;
    MovementSuggestion suggestion;
    QString error;
    try {
      const MovementDetection d =
          detectFrameMovement(context->drive, *context->frames, context->method, DriveDetectionOptions{}, frame);
      suggestion.estimate = d.estimate;
      suggestion.vectors.reserve(d.vectors.size());
      for (const MotionVector& v : d.vectors)
        suggestion.vectors.push_back({QPointF(v.from.x, v.from.y), QPointF(v.to.x, v.to.y), v.inlier});
    } catch (const std::exception& e) {
      error = QString::fromLocal8Bit(e.what());
    }
    // Queued to the GUI thread; dropped by Qt if this object is gone by then.
    QMetaObject::invokeMethod(
        this,
        [this, generation = context->generation, frame, suggestion = std::move(suggestion), error] {
          {
            std::lock_guard lock(m_mutex);
            if (generation != m_generation) return;  // from a drive no longer open
          }
          if (error.isEmpty())
            emit suggestionReady(frame, suggestion);
          else
            emit suggestionFailed(frame, error);
        },
        Qt::QueuedConnection);
  }
}

}  // namespace digihead
