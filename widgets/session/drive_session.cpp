#include "session/drive_session.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <QStringList>
#include <QTimer>
#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <system_error>

#include "annotate/mask_propagation.h"
#include "common/image_geometry.h"
#include "jobs/job_runner.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/detection_file.h"
#include "movement/drive_movement_detection.h"
#include "movement/movement_evaluation.h"
#include "views/counted_text.h"

namespace digihead {

namespace {
constexpr std::size_t kCacheFrames = 64;  // ~60 MB of 640×480 colour frames

/// Where a drive-wide detection is kept between sessions: the drive's cache/
/// (outside annotations/ and truth/), in `digihead-cli detect --out`'s format,
/// beside a key saying what it was detected from.
std::filesystem::path keptDetectionPath(const Drive& drive, const std::string& detector) {
  return drive.dir() / "cache" / ("detection_" + detector + ".csv");
}
std::filesystem::path keptDetectionKeyPath(std::filesystem::path csv) { return csv.replace_extension(".json"); }

/// What a kept detection must match to be used again: the detector and the
/// frames it saw (lag, first and last frame, how many, their size).
QJsonObject detectionKey(const Drive& drive, const FrameSource& src, const std::string& detector) {
  const cv::Size size = src.frameSize();
  return QJsonObject{{"version", 1},
                     {"detector", QString::fromStdString(detector)},
                     {"lag", drive.movementLag()},
                     {"first_frame", src.firstFrame()},
                     {"last_frame", src.lastFrame()},
                     {"frames", static_cast<qint64>(src.presentFrames().size())},
                     {"width", size.width},
                     {"height", size.height}};
}

/// Writes the detection and then its key, each atomically (a key never
/// describes a half-written file). @throws std::exception on failure
void keepDetection(const std::filesystem::path& csv, const std::vector<MovementEstimate>& estimates, int width,
                   const QJsonObject& key) {
  std::filesystem::create_directories(csv.parent_path());
  writeDetections(csv, estimates, width);
  QSaveFile file(QString::fromStdString(keptDetectionKeyPath(csv).string()));
  if (!file.open(QIODevice::WriteOnly) || file.write(QJsonDocument(key).toJson()) < 0 || !file.commit())
    throw std::runtime_error("cannot write " + keptDetectionKeyPath(csv).string() + ": " + file.errorString().toStdString());
}

/// The kept detection if its key matches `key`; none otherwise (or if unreadable).
std::optional<std::vector<MovementEstimate>> keptDetection(const std::filesystem::path& csv, const QJsonObject& key) {
  QFile file(QString::fromStdString(keptDetectionKeyPath(csv).string()));
  if (!std::filesystem::exists(csv) || !file.open(QIODevice::ReadOnly)) return std::nullopt;
  if (QJsonDocument::fromJson(file.readAll()).object() != key) return std::nullopt;
  std::vector<MovementEstimate> estimates;
  for (const DetectionRow& row : readDetections(csv)) estimates.push_back(row.estimate);
  return estimates;
}
}  // namespace

DriveSession::DriveSession(JobRunner* jobs, QObject* parent) : QObject(parent), m_jobs(jobs) {
  // Dots come in bursts (accept, step, accept): refit once they pause.
  m_recalibrateTimer = new QTimer(this);
  m_recalibrateTimer->setSingleShot(true);
  m_recalibrateTimer->setInterval(400);
  connect(m_recalibrateTimer, &QTimer::timeout, this, &DriveSession::recalibrateDetection);
}

DriveSession::~DriveSession() = default;

PendingDrive DriveSession::load(const QString& dir) const {
  PendingDrive p{Drive::open(dir.toStdString()), nullptr, std::nullopt, {}, false};
  p.frames = std::make_unique<FrameCache>(p.drive.openFrames(), kCacheFrames);
  // Read movement.csv now, so a malformed file is reported before any pane changes.
  p.dots = AnnotationStore(p.drive.annotationsDir()).readMovement(p.frames->source().frameSize());
  std::error_code ec;
  p.reopened = m_drive && std::filesystem::equivalent(m_drive->dir(), p.drive.dir(), ec);
  return p;
}

std::optional<QString> DriveSession::lock(PendingDrive& pending, bool force) const {
  if (pending.reopened) return std::nullopt;
  DriveLock l = DriveLock::acquire(pending.drive.dir(), "digihead workbench", force);
  if (!l.held()) return l.holder() ? QString::fromStdString(l.holder()->describe()) : tr("another program");
  pending.lock = std::move(l);
  return std::nullopt;
}

void DriveSession::adopt(PendingDrive pending) {
  m_drive = std::move(pending.drive);
  m_frames = std::move(pending.frames);
  if (!pending.reopened) m_lock = std::move(pending.lock);  // releases the previous drive's lock
  m_dots = std::move(pending.dots);
  m_detected.clear();
  m_detectedBase.reset();
  m_detectionCalibration.reset();
  m_recalibrateTimer->stop();
  if (m_detectJob) m_jobs->cancel(m_detectJob);
  m_detectJob = 0;
  if (m_recalibrateJob) m_jobs->cancel(m_recalibrateJob);
  m_recalibrateJob = 0;
  m_skippedNote.clear();
  emit driveOpened();
}

void DriveSession::releaseLock() {
  if (m_lock) m_lock->release();
}

void DriveSession::setMovementDot(const MovementDot& dot) {
  if (!isOpen()) return;
  m_dots.set(dot);
  movementDotChanged(dot.frame);
}

bool DriveSession::removeMovementDot(int frame) {
  if (!isOpen() || !m_dots.remove(frame)) return false;
  movementDotChanged(frame);
  return true;
}

void DriveSession::movementDotChanged(int frame) {
  // Saved with every change, so there is never unsaved dot work to lose.
  try {
    annotations().writeMovement(m_dots);
  } catch (const std::exception& e) {
    emit saveFailed(QString::fromLocal8Bit(e.what()));
  }
  emit movementDotsChanged(frame);
  emit annotationsChanged();
  if (m_detectedBase) m_recalibrateTimer->start();
}

std::optional<double> DriveSession::shiftOf(int frame) const {
  if (!isOpen()) return std::nullopt;
  if (const MovementDot* d = m_dots.find(frame)) return d->x - imageCentre(frames().frameSize()).x;
  const auto it = m_detected.find(frame);
  if (it != m_detected.end() && it->second.valid()) return it->second.shiftX;
  return std::nullopt;
}

FrameShifts DriveSession::frameShifts() const {
  FrameShifts shifts;
  if (!isOpen()) return shifts;
  for (const auto& [f, e] : m_detected)
    if (e.valid()) shifts[f] = e.shiftX;
  const double centre = imageCentre(frames().frameSize()).x;
  for (const auto& [f, dot] : m_dots.dots()) shifts[f] = dot.x - centre;
  return shifts;
}

double DriveSession::shiftBetween(int from, int to) const {
  if (!m_drive) return 0;
  return detectedShiftBetween(m_detected, m_drive->movementLag(), from, to);
}

std::vector<int> DriveSession::framesDue(bool regions) const {
  if (!isOpen()) return {};
  const FrameSource& src = frames();
  std::map<int, MovementClass> classes;
  const int width = src.frameSize().width;
  for (const auto& [f, e] : m_detected)
    if (e.valid()) classes[f] = m_classifier.classify(e.shiftX, width);
  const std::vector<int> due = m_schedule.dueFrames(src.presentFrames(), src.firstFrame(), classes);
  std::set<int> done;
  if (regions) {
    const std::vector<int> masks = annotations().maskFrames();
    done.insert(masks.begin(), masks.end());
    return AnnotationSchedule::remaining(due, done);
  }
  // A dot needs frame t − lag: where it is not in the drive (the first lag
  // frames, a gap) no dot can be placed, so none is due.
  const int lag = m_drive->movementLag();
  std::vector<int> placeable;
  for (int f : due)
    if (f - lag >= src.firstFrame() && src.has(f - lag)) placeable.push_back(f);
  for (const auto& [f, d] : m_dots.dots()) done.insert(f);
  return AnnotationSchedule::remaining(placeable, done);
}

void DriveSession::setDetectedMovement(const std::vector<MovementEstimate>& estimates) {
  m_detected.clear();
  for (const MovementEstimate& e : estimates) m_detected[e.frame] = e;
  emit detectionChanged();
}

int DriveSession::detectMovement(const std::string& method) {
  if (!m_drive) return 0;
  if (method != m_detectMethod) {
    m_detectMethod = method;
    emit detectionMethodChanged();
  }
  if (m_detectJob) m_jobs->cancel(m_detectJob);
  const Drive drive = *m_drive;
  CalibratedMethodOptions options;
  options.detection.workers = m_jobs->maxWorkers();  // the GUI thread keeps a core of its own
  // As the CLI does: an unreadable frame is skipped (no estimate) and
  // reported, instead of failing the whole drive.
  auto unreadable = std::make_shared<UnreadableFrames>(UnreadableFramePolicy::Skip);
  options.detection.unreadable = unreadable.get();
  m_skippedNote.clear();
  // Kept in the drive's cache/ for the next session (loadKeptDetection() reloads it while its key matches).
  const std::filesystem::path kept = keptDetectionPath(*m_drive, detectorOfVisualMethod(method));
  const QJsonObject key = detectionKey(*m_drive, frames(), detectorOfVisualMethod(method));
  const int width = frames().frameSize().width;
  auto keepError = std::make_shared<QString>();
  auto out = std::make_shared<std::vector<MovementEstimate>>();
  const std::filesystem::path dir = m_drive->dir();
  // A calibrated method runs its base detector; the gains are fitted
  // afterwards, and again whenever the dots change (recalibrateDetection).
  const bool calibrated = isCalibratedMethod(method);
  const std::string detector = detectorOfVisualMethod(method);
  m_detectJob = m_jobs->start(
      tr("Detecting movement"),
      [drive, detector, options, out, unreadable, kept, key, width, keepError](const JobControl& job) {
        *out = visualMethodEstimates(drive, detector, FrameRange{}, options, job);
        try {
          keepDetection(kept, *out, width, key);
        } catch (const std::exception& e) {  // the detection stands; only the next session detects again
          *keepError = QString::fromLocal8Bit(e.what());
        }
        return QVariant(static_cast<qulonglong>(out->size()));
      },
      [this, out, dir, method, calibrated, unreadable, keepError](const JobResult& r) {
        m_detectJob = 0;
        if (!m_drive || m_drive->dir() != dir) return;  // another drive was opened meanwhile
        if (r.outcome == JobResult::Outcome::Failed) emit failed(r.error);
        if (r.outcome != JobResult::Outcome::Finished) return;
        m_skippedNote = skippedFramesNote(*unreadable);
        if (!keepError->isEmpty()) m_skippedNote += tr(" — not kept for the next session: %1").arg(*keepError);
        m_detectionCalibration.reset();
        m_detectedBase.reset();
        if (calibrated) {
          m_detectedBase = std::move(out);
          recalibrateDetection();
          return;
        }
        setDetectedMovement(*out);
        emit message(
            tr("Movement detected on %1 frames (%2).").arg(out->size()).arg(QString::fromStdString(method)) + m_skippedNote,
            m_skippedNote.isEmpty() ? 5000 : 15000);
      });
  return m_detectJob;
}

QString DriveSession::skippedFramesNote(const UnreadableFrames& unreadable) {
  const std::vector<SkippedFrame> skipped = unreadable.skipped();
  if (skipped.empty()) return {};
  constexpr std::size_t kListed = 10;
  QStringList frames;
  for (std::size_t i = 0; i < skipped.size() && i < kListed; ++i) frames << QString::number(skipped[i].frame);
  if (skipped.size() > kListed) frames << QStringLiteral("…");
  if (skipped.size() == 1) return tr(" — skipped 1 unreadable frame: %1").arg(frames.join(", "));
  return tr(" — skipped %1 unreadable frames: %2").arg(skipped.size()).arg(frames.join(", "));
}

void DriveSession::loadKeptDetection() {
  if (!isOpen()) return;
  const std::string detector = detectorOfVisualMethod(m_detectMethod);
  const std::filesystem::path csv = keptDetectionPath(*m_drive, detector);
  if (!std::filesystem::exists(csv)) return;
  const QJsonObject key = detectionKey(*m_drive, frames(), detector);
  auto out = std::make_shared<std::optional<std::vector<MovementEstimate>>>();
  const std::filesystem::path dir = m_drive->dir();
  const std::string method = m_detectMethod;
  m_jobs->start(
      tr("Loading the kept detection"),
      [csv, key, out](const JobControl&) {
        *out = keptDetection(csv, key);
        return QVariant(static_cast<qulonglong>(*out ? (*out)->size() : 0));
      },
      [this, out, dir, method, csv](const JobResult& r) {
        // Not if another drive was opened, a detection started or the method changed meanwhile.
        if (!m_drive || m_drive->dir() != dir || m_detectJob || method != m_detectMethod || !m_detected.empty()) return;
        if (r.outcome == JobResult::Outcome::Failed) {  // a damaged file: detect again
          emit message(tr("The kept detection cannot be read (%1): detect movement again.").arg(r.error), 10000);
          return;
        }
        if (r.outcome != JobResult::Outcome::Finished || !*out) return;
        if (isCalibratedMethod(method)) {
          m_detectedBase = std::make_shared<const std::vector<MovementEstimate>>(std::move(**out));
          recalibrateDetection();
          return;
        }
        setDetectedMovement(**out);
        emit message(tr("Movement detection of the last session (%1).").arg(QString::fromStdString(csv.string())), 5000);
      });
}

void DriveSession::recalibrateDetection() {
  if (!isOpen() || !m_detectedBase) return;
  if (m_recalibrateJob) m_jobs->cancel(m_recalibrateJob);
  // The dots as they are now (they may change while the job runs); the base
  // is shared, never changed.
  const std::vector<GoldMovement> gold = goldFromDots(m_dots, frames().frameSize());
  const auto base = m_detectedBase;
  auto result = std::make_shared<std::pair<MovementCalibration, std::vector<MovementEstimate>>>();
  const std::filesystem::path dir = m_drive->dir();
  // Fitted on all dots, as calibratedMethodEstimates() fits the gains it
  // applies off the dots' frames (its folds only score the dots' own frames;
  // these are suggestions, not scores), so on every frame without a dot it
  // is exactly core's klt-cal — without running the detector again.
  m_recalibrateJob = m_jobs->start(
      tr("Recalibrating movement"),
      [gold, base, result](const JobControl&) {  // milliseconds even on an hour-long drive
        result->first = MovementCalibration::fit(gold, *base);
        result->second = result->first.apply(*base);
        return QVariant(static_cast<qulonglong>(result->second.size()));
      },
      [this, result, dir](const JobResult& r) {
        m_recalibrateJob = 0;
        if (!m_drive || m_drive->dir() != dir || !m_detectedBase) return;
        if (r.outcome == JobResult::Outcome::Failed) emit failed(r.error);
        if (r.outcome != JobResult::Outcome::Finished) return;
        m_detectionCalibration = result->first;
        ++m_recalibrations;
        setDetectedMovement(result->second);
        const MovementCalibration& c = result->first;
        emit message(tr("Movement on %1 frames (%2: gains %3 / %4 from %5).")
                             .arg(result->second.size())
                             .arg(QString::fromStdString(m_detectMethod))
                             .arg(c.rotationGain(), 0, 'f', 3)
                             .arg(c.parallaxGain(), 0, 'f', 3)
                             .arg(counted(c.dots(), tr("%1 dot"), tr("%1 dots"))) +
                         m_skippedNote,
                     m_skippedNote.isEmpty() ? 5000 : 15000);
      });
}

}  // namespace digihead
