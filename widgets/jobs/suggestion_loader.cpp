#include "jobs/suggestion_loader.h"

#include "jobs/job_runner.h"
#include "jobs/thread_priority.h"
#include "movement/drive_movement_detection.h"

namespace digihead {

struct SuggestionLoader::Context {
  Drive drive;
  std::string method;
  std::unique_ptr<FrameSource> frames;  // used by the lane's worker only, one request at a time
};

SuggestionLoader::SuggestionLoader(JobRunner* jobs, QObject* parent) : QObject(parent), m_jobs(jobs) {
  if (m_jobs) m_lane = m_jobs->addLane(QStringLiteral("point vectors"));
}

SuggestionLoader::~SuggestionLoader() {
  if (m_jobs) m_jobs->removeLane(m_lane);
}

void SuggestionLoader::setDrive(const Drive& drive, const FrameSource& frames, const std::string& method) {
  if (m_jobs) m_jobs->cancelLane(m_lane);  // nothing from the previous drive is delivered
  m_context = std::make_shared<Context>(Context{drive, method, frames.clone()});
}

void SuggestionLoader::clear() {
  if (m_jobs) m_jobs->cancelLane(m_lane);
  m_context.reset();
}

void SuggestionLoader::request(int frame) {
  if (!m_jobs || !m_context) return;
  auto out = std::make_shared<MovementSuggestion>();
  m_jobs->startLatest(
      m_lane,
      [context = m_context, frame, out](const JobControl&) {
        lowerThisThreadsPriority(2);  // behind the GUI and the frame decoder, ahead of batch jobs
        const MovementDetection d =
            detectFrameMovement(context->drive, *context->frames, context->method, DriveDetectionOptions{}, frame);
        out->estimate = d.estimate;
        out->vectors.reserve(d.vectors.size());
        for (const MotionVector& v : d.vectors)
          out->vectors.push_back({QPointF(v.from.x, v.from.y), QPointF(v.to.x, v.to.y), v.inlier});
        return QVariant();
      },
      [this, frame, out](const JobResult& r) {
        if (r.outcome == JobResult::Outcome::Finished) emit suggestionReady(frame, *out);
        else if (r.outcome == JobResult::Outcome::Failed) emit suggestionFailed(frame, r.error);
      });
}

bool SuggestionLoader::idle() const { return !m_jobs || m_jobs->laneIdle(m_lane); }

std::string SuggestionLoader::method() const { return m_context ? m_context->method : std::string(); }

}  // namespace digihead
