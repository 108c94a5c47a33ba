#include "session/appearance_assistant.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include <opencv2/core.hpp>

#include "appearance/appearance_annotation.h"
#include "common/error.h"
#include "drive/annotation_store.h"
#include "drive/frame_source.h"
#include "jobs/job_runner.h"
#include "views/counted_text.h"

namespace digihead {

namespace {

/// What one job hands back to the GUI thread.
struct AssistOutcome {
  std::shared_ptr<const AppearanceModel> model;
  cv::Mat labels;
  AppearanceTrainingStats stats;
  double trainSeconds = 0;
  QString message;  // why nothing was trained (not an error)
};

/// Appends the saved hand masks of `frames` (frame, class), with their images, to `training`.
void addHandFrames(std::vector<AppearanceTrainingFrame>& training, FrameSource& source, const Drive& drive,
                   const std::vector<std::pair<int, MovementClass>>& frames, const JobControl& job) {
  const AnnotationStore store(drive.annotationsDir());
  for (const auto& [f, c] : frames) {
    if (job.stopRequested()) throw JobCancelled{};
    cv::Mat bgr = source.read(f, FrameMode::Color);
    cv::Mat mask = store.readMask(f, bgr.size());
    training.push_back({std::move(bgr), std::move(mask), c});
  }
}

/// Trains `out.model` on `training`, timed; false (and no model) when there is
/// nothing to learn from yet: no frames, or only one label painted.
bool trainInto(AssistOutcome& out, const std::vector<AppearanceTrainingFrame>& training,
               const AppearanceOptions& options, const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  bool trained = true;
  try {
    out.model = std::make_shared<const AppearanceModel>(trainAppearance(training, options, job, &out.stats));
  } catch (const std::invalid_argument&) {
    trained = false;
  }
  out.trainSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return trained;
}

}  // namespace

AppearanceAssistant::AppearanceAssistant(JobRunner* jobs, QObject* parent) : QObject(parent), m_jobs(jobs) {
  // Long enough that a stroke and the next one are one retrain, short enough
  // that the prediction follows within about a second of the last stroke.
  m_delay.setSingleShot(true);
  m_delay.setInterval(400);
  connect(&m_delay, &QTimer::timeout, this, [this] { start(true); });
}

AppearanceAssistant::~AppearanceAssistant() {
  if (m_job && m_jobs) m_jobs->cancel(m_job);
  if (m_relearnJob && m_jobs) m_jobs->cancel(m_relearnJob);
}

void AppearanceAssistant::setDrive(std::optional<Drive> drive, ClassOf classOf) {
  if (m_job && m_jobs) m_jobs->cancel(m_job);
  if (m_relearnJob && m_jobs) m_jobs->cancel(m_relearnJob);
  m_job = m_relearnJob = 0;
  ++m_generation;
  m_delay.stop();
  m_drive = std::move(drive);
  m_classOf = std::move(classOf);
  m_model.reset();
  m_trained = 0;
  m_frame = -1;
  m_mask = cv::Mat();
}

void AppearanceAssistant::setEnabled(bool on) {
  if (m_enabled == on) return;
  m_enabled = on;
  if (!on) {
    if (m_job && m_jobs) m_jobs->cancel(m_job);
    m_job = 0;
    ++m_generation;
    m_delay.stop();
    emit statusChanged({});
    return;
  }
  if (m_frame >= 0) start(!m_model);
}

void AppearanceAssistant::paintingChanged(int frame, const cv::Mat& mask) {
  m_frame = frame;
  m_mask = mask.clone();
  if (m_enabled && m_drive) m_delay.start();
}

void AppearanceAssistant::frameShown(int frame, const cv::Mat& mask) {
  m_frame = frame;
  m_mask = mask.clone();
  m_delay.stop();
  if (m_enabled && m_drive) start(!m_model);
}

void AppearanceAssistant::start(bool retrain) {
  if (!m_enabled || !m_drive || !m_jobs || m_frame < 0) return;
  if (m_job) m_jobs->cancel(m_job);  // a newer request replaces an older one
  const int generation = ++m_generation;
  const int frame = m_frame;
  const MovementClass cls = m_classOf ? m_classOf(frame) : 0;
  // The nearest frames with a saved mask, besides this one (whose painting may be unsaved).
  std::vector<std::pair<int, MovementClass>> neighbours;
  if (retrain) {
    std::vector<int> saved = AnnotationStore(m_drive->annotationsDir()).maskFrames();
    saved.erase(std::remove(saved.begin(), saved.end(), frame), saved.end());
    std::stable_sort(saved.begin(), saved.end(), [frame](int a, int b) { return std::abs(a - frame) < std::abs(b - frame); });
    if (static_cast<int>(saved.size()) > m_neighbours) saved.resize(static_cast<std::size_t>(m_neighbours));
    for (int f : saved) neighbours.emplace_back(f, m_classOf ? m_classOf(f) : 0);
  }
  auto out = std::make_shared<AssistOutcome>();
  emit statusChanged(retrain ? tr("Classifier: training…") : tr("Classifier: predicting…"));
  m_job = m_jobs->start(
      retrain ? tr("Training the appearance classifier") : tr("Classifier prediction"),
      [drive = *m_drive, frame, cls, mask = m_mask, neighbours, retrain, model = m_model, options = m_options,
       threshold = m_threshold, out](const JobControl& job) {
        const auto frames = drive.openFrames();
        const cv::Mat bgr = frames->read(frame, FrameMode::Color);
        out->model = model;
        if (retrain) {
          std::vector<AppearanceTrainingFrame> training;
          if (!mask.empty() && mask.size() == bgr.size() && cv::countNonZero(mask) > 0) training.push_back({bgr, mask, cls});
          addHandFrames(training, *frames, drive, neighbours, job);
          if (!trainInto(*out, training, options, job)) {
            out->model = model;
            out->message = QObject::tr("Classifier: paint both safe and unsafe to train it.");
          }
        }
        if (out->model) out->labels = annotateFrame(*out->model, bgr, cls, ThresholdRule(threshold)).mask;
        return QVariant();
      },
      [this, generation, frame, retrain, out](const JobResult& r) {
        if (generation != m_generation) return;  // replaced by a newer request
        m_job = 0;
        if (r.outcome == JobResult::Outcome::Failed) {
          emit statusChanged(tr("Classifier: %1").arg(r.error));
          return;
        }
        if (r.outcome != JobResult::Outcome::Finished) return;
        if (retrain && out->message.isEmpty()) {
          m_model = out->model;
          m_stats = out->stats;
          m_trainSeconds = out->trainSeconds;
          ++m_trained;
        }
        if (!out->message.isEmpty())
          emit statusChanged(out->message);
        else if (m_model)
          emit statusChanged(tr("Classifier: trained on %1, %2 safe / %3 unsafe samples (%4 s).")
                                 .arg(counted(m_stats.frames, tr("%1 frame"), tr("%1 frames")))
                                 .arg(m_stats.safeKept)
                                 .arg(m_stats.unsafeKept)
                                 .arg(m_trainSeconds, 0, 'f', 2));
        if (!out->labels.empty()) emit predictionReady(frame, out->labels);
        if (frame != m_frame && m_model) start(false);  // the user moved on meanwhile: predict the frame now shown
      });
}

int AppearanceAssistant::relearnFromDrive() {
  if (!m_drive || !m_jobs) return 0;
  if (m_relearnJob) m_jobs->cancel(m_relearnJob);  // the newer corrections win
  std::vector<int> saved = AnnotationStore(m_drive->annotationsDir()).maskFrames();
  if (static_cast<int>(saved.size()) > kRelearnFrames) {
    std::vector<int> spread;
    for (int i = 0; i < kRelearnFrames; ++i) spread.push_back(saved[saved.size() * static_cast<std::size_t>(i) / kRelearnFrames]);
    saved = std::move(spread);
  }
  std::vector<std::pair<int, MovementClass>> frames;
  for (int f : saved) frames.emplace_back(f, m_classOf ? m_classOf(f) : 0);
  const int generation = m_generation;
  auto out = std::make_shared<AssistOutcome>();
  m_relearnJob = m_jobs->start(
      tr("Retraining the classifier on the hand masks"),
      [drive = *m_drive, frames, options = m_options, out](const JobControl& job) {
        std::vector<AppearanceTrainingFrame> training;
        addHandFrames(training, *drive.openFrames(), drive, frames, job);
        if (!trainInto(*out, training, options, job))
          out->message = QObject::tr("Nothing to relearn the classifier from: the hand masks need both safe and unsafe.");
        return QVariant();
      },
      [this, generation, out](const JobResult& r) {
        if (generation != m_generation) return;  // another drive meanwhile
        m_relearnJob = 0;
        if (r.outcome == JobResult::Outcome::Failed) return emit relearnFinished(false, tr("Relearning failed: %1").arg(r.error));
        if (r.outcome != JobResult::Outcome::Finished) return emit relearnFinished(false, tr("Relearning cancelled."));
        if (!out->model) return emit relearnFinished(false, out->message);
        m_model = out->model;
        m_stats = out->stats;
        m_trainSeconds = out->trainSeconds;
        ++m_trained;
        emit relearnFinished(true, tr("Classifier: retrained on %1 (%2 s).").arg(counted(m_stats.frames, tr("%1 hand frame"), tr("%1 hand frames"))).arg(m_trainSeconds, 0, 'f', 2));
      });
  return m_relearnJob;
}

}  // namespace digihead
