#include "session/review_queue.h"

#include <QVariant>
#include <algorithm>
#include <charconv>
#include <fstream>
#include <iterator>
#include <unordered_map>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "annotate/drive_annotation.h"
#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/frame_file_name.h"
#include "drive/frame_source.h"
#include "drive/output_guard.h"
#include "drive/unreadable_frames.h"
#include "jobs/job_runner.h"

namespace digihead {

namespace fs = std::filesystem;

namespace {

fs::path summaryPath(const fs::path& autoDir) { return autoDir / "summary.json"; }

std::optional<nlohmann::json> readSummary(const fs::path& autoDir) {
  std::ifstream in(summaryPath(autoDir));
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != ReviewQueue::kSummaryFormat) return std::nullopt;
  return j;
}

/// Frame numbers of the NNNNNN.png files in `dir`, ascending.
std::vector<int> pngFrames(const fs::path& dir) {
  std::vector<int> frames;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".png") continue;
    int f = 0;
    const std::string stem = e.path().stem().string();
    const auto [end, err] = std::from_chars(stem.data(), stem.data() + stem.size(), f);
    if (err == std::errc() && end == stem.data() + stem.size()) frames.push_back(f);
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

/// Region doubt of each of `frames` from its confidence PNG; PNGs with the
/// same bytes (the grids': one per class) are decoded once.
std::map<int, double> doubtsOf(const fs::path& autoDir, const std::vector<int>& frames, double band, const JobControl& job) {
  std::map<int, double> out;
  std::unordered_map<std::string, double> byBytes;
  std::size_t done = 0;
  for (int f : frames) {
    if (job.stopRequested()) throw JobCancelled{};
    std::ifstream in(autoDir / "confidence" / frameFileName(f, "png"), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    double d = 1.0;  // no confidence: doubt it wholly
    if (const auto it = byBytes.find(bytes); it != byBytes.end()) {
      d = it->second;
    } else if (!bytes.empty()) {
      const std::vector<uchar> buf(bytes.begin(), bytes.end());
      const cv::Mat c = cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
      if (!c.empty()) d = regionDoubt(c, band);
      if (byBytes.size() < 64) byBytes.emplace(bytes, d);
    }
    out[f] = d;
    job.report(++done, frames.size());
  }
  return out;
}

void writeSummary(const fs::path& autoDir, const std::string& annotator, bool complete, double band,
                  const std::map<int, double>& doubts, const UnreadableFrames* unreadable) {
  nlohmann::json j{{"format", ReviewQueue::kSummaryFormat}, {"version", 1}, {"complete", complete},
                   {"annotator", annotator}, {"unsure_band", band}};
  nlohmann::json frames = nlohmann::json::array();
  for (const auto& [f, d] : doubts) frames.push_back({f, d});
  j["frames"] = std::move(frames);
  nlohmann::json skipped = nlohmann::json::array();
  if (unreadable)
    for (const SkippedFrame& s : unreadable->skipped()) skipped.push_back(s.frame);
  j["unreadable"] = std::move(skipped);
  writeFileAtomically(summaryPath(autoDir), j.dump(1));
}

}  // namespace

std::map<int, double> readAutoAnnotations(const fs::path& autoDir, double unsureBand, const JobControl& job) {
  const std::optional<nlohmann::json> s = readSummary(autoDir);
  if (!s) return {};
  if (s->value("complete", false) && s->contains("frames")) {
    std::map<int, double> out;
    for (const auto& row : (*s)["frames"])
      if (row.is_array() && row.size() == 2) out[row[0].get<int>()] = row[1].get<double>();
    return out;
  }
  // An unfinished run: whatever whole files it left.
  return doubtsOf(autoDir, pngFrames(autoDir / "regions"), unsureBand, job);
}

ReviewQueue::ReviewQueue(JobRunner* jobs, QObject* parent) : QObject(parent), m_jobs(jobs) {
  m_relearnTimer.setSingleShot(true);
  m_relearnTimer.setInterval(800);  // a burst of accepts and saves relearns once
  connect(&m_relearnTimer, &QTimer::timeout, this, [this] {
    m_relearnPending = true;
    emit relearnRequested();
  });
}

void ReviewQueue::setLearnFromCorrections(bool on) {
  m_learn = on;
  if (!on) {
    m_relearnTimer.stop();
    m_relearnPending = false;
  }
}

ReviewQueue::~ReviewQueue() {
  if (m_jobs && m_annotateJob) m_jobs->cancel(m_annotateJob);
  if (m_jobs && m_loadJob) m_jobs->cancel(m_loadJob);
}

void ReviewQueue::endRun() {
  if (!m_jobs || !m_annotateJob) return;
  ++m_generation;  // its result belongs to the drive let go of
  const int id = std::exchange(m_annotateJob, 0);
  m_jobs->cancelAndWait(id);
}

int ReviewQueue::setDrive(std::optional<Drive> drive) {
  ++m_generation;
  if (m_jobs && m_annotateJob) m_jobs->cancel(m_annotateJob);
  if (m_jobs && m_loadJob) m_jobs->cancel(m_loadJob);
  m_annotateJob = m_loadJob = 0;
  m_drive = std::move(drive);
  m_evidence.clear();
  m_movementConfidence.clear();
  m_hand.clear();
  m_cursor = 0;
  m_visited = -1;
  m_lastKind.reset();
  m_relearnTimer.stop();
  m_relearnPending = false;
  reorder();
  if (m_drive && fs::exists(summaryPath(autoDir(*m_drive)))) load();
  return m_loadJob;
}

void ReviewQueue::load() {
  if (!m_jobs || !m_drive) return;
  const fs::path dir = autoDir(*m_drive);
  const double band = m_options.unsureBand;
  const int generation = m_generation;
  auto result = std::make_shared<std::map<int, double>>();
  m_loadJob = m_jobs->start(
      tr("Loading auto-annotations"),
      [dir, band, result](const JobControl& job) {
        *result = readAutoAnnotations(dir, band, job);
        return QVariant(static_cast<qulonglong>(result->size()));
      },
      [this, generation, result](const JobResult& r) {
        if (generation != m_generation) return;
        m_loadJob = 0;
        if (r.outcome == JobResult::Outcome::Finished) apply(*result);
      });
}

void ReviewQueue::apply(const std::map<int, double>& doubts) {
  m_evidence.clear();
  for (const auto& [f, d] : doubts) {
    FrameEvidence e;
    e.frame = f;
    e.regionDoubt = d;
    m_evidence.emplace(f, e);
  }
  m_cursor = 0;
  m_visited = -1;
  reorder();
}

int ReviewQueue::annotate(std::shared_ptr<const FrameAnnotator> annotator, FrameShifts shifts) {
  if (!m_jobs || !m_drive || !annotator || m_annotateJob) return 0;
  if (m_loadJob) m_jobs->cancel(m_loadJob);
  m_loadJob = 0;
  const Drive drive = *m_drive;
  const double band = m_options.unsureBand;
  const int generation = ++m_generation;
  m_lastKind = annotator->kind();
  const int workers = m_jobs->maxWorkers();  // the GUI thread keeps a core of its own, as for detection
  auto result = std::make_shared<std::map<int, double>>();
  auto note = std::make_shared<std::string>();
  m_annotateJob = m_jobs->start(
      tr("Annotating the drive"),
      [drive, annotator, shifts = std::move(shifts), band, workers, result, note](const JobControl& job) {
        const fs::path dir = autoDir(drive);
        checkOutputOutsideDrives(dir, {drive.dir()});
        std::error_code ec;
        if (fs::exists(dir) && !fs::is_empty(dir, ec) && !readSummary(dir))
          throw InputError(dir.string(), "",
                           "holds files no auto-annotation run wrote (no summary.json of this format); move them "
                           "away and annotate again");
        fs::create_directories(dir);
        const std::string kind = annotatorName(annotator->kind());
        writeSummary(dir, kind, false, band, {}, nullptr);  // marks the folder as the auto run's
        UnreadableFrames unreadable;
        DriveAnnotationOptions o;
        o.confidence = true;
        o.unreadable = &unreadable;
        o.workers = workers;
        const DriveAnnotationResult r = annotateDrive(drive, *annotator, shifts, dir, o, job);
        // Frames this run wrote; anything else in the folder is an earlier run's and goes.
        std::vector<int> written;
        {
          const std::unique_ptr<FrameSource> src = drive.openFrames();
          for (int f = src->firstFrame(); f <= src->lastFrame(); ++f)
            if (src->has(f) && fs::exists(dir / "regions" / frameFileName(f, "png"))) written.push_back(f);
        }
        for (const char* sub : {"regions", "confidence"})
          for (int f : pngFrames(dir / sub))
            if (!std::binary_search(written.begin(), written.end(), f) || unreadable.contains(f))
              fs::remove(dir / sub / frameFileName(f, "png"), ec);
        std::erase_if(written, [&](int f) { return unreadable.contains(f); });
        *result = doubtsOf(dir, written, band, job);
        writeSummary(dir, kind, true, band, *result, &unreadable);
        *note = std::to_string(written.size()) + " frames";
        if (r.framesUnreadable) *note += ", " + std::to_string(r.framesUnreadable) + " unreadable skipped";
        if (r.framesWithoutClass) *note += ", " + std::to_string(r.framesWithoutClass) + " without a movement class (Center)";
        return QVariant(static_cast<qulonglong>(written.size()));
      },
      [this, generation, result, note](const JobResult& r) {
        if (generation != m_generation) return;
        m_annotateJob = 0;
        if (r.outcome == JobResult::Outcome::Finished) {
          apply(*result);
          emit annotateFinished(tr("Annotated the drive into auto/: %1.").arg(QString::fromStdString(*note)), true);
          return;
        }
        load();  // the whole files a cancelled or failed run left
        emit annotateFinished(r.outcome == JobResult::Outcome::Cancelled
                                  ? tr("Annotate Drive cancelled: the frames written so far are kept in auto/.")
                                  : tr("Annotate Drive failed: %1").arg(r.error),
                              false);
      });
  return m_annotateJob;
}

void ReviewQueue::setMovementConfidence(std::map<int, double> confidence) {
  m_movementConfidence = std::move(confidence);
  reorder();
}

void ReviewQueue::setHandFrames(std::vector<int> frames) {
  // A frame the tool had annotated that now has a hand mask is a correction (or an accept): something to learn
  // (the window rebuilds the grids or retrains the classifier, whichever annotated the drive).
  if (m_learn && m_lastKind)
    for (int f : frames)
      if (hasAuto(f) && !std::binary_search(m_hand.begin(), m_hand.end(), f)) {
        m_relearnTimer.start();
        break;
      }
  m_hand = std::move(frames);
  reorder();
}

void ReviewQueue::setOptions(const ReviewOrderOptions& o) {
  m_options = o;
  reorder();
}

void ReviewQueue::reorder() {
  std::vector<FrameEvidence> evidence;
  evidence.reserve(m_evidence.size());
  for (auto [f, e] : m_evidence) {
    const auto it = m_movementConfidence.find(f);
    e.movementConfidence = it != m_movementConfidence.end() ? std::optional<double>(it->second) : std::nullopt;
    evidence.push_back(e);
  }
  m_queue = reviewOrder(evidence, m_hand, m_options);
  m_position.clear();
  for (std::size_t i = 0; i < m_queue.size(); ++i) m_position[m_queue[i].frame] = i;
  emit changed();
}

std::optional<std::pair<std::filesystem::path, std::filesystem::path>> ReviewQueue::autoFiles(int frame) const {
  if (!m_drive || !hasAuto(frame)) return std::nullopt;
  const std::string name = frameFileName(frame, "png");
  return std::make_pair(autoDir(*m_drive) / "regions" / name, autoDir(*m_drive) / "confidence" / name);
}

cv::Mat ReviewQueue::autoMask(int frame) const {
  const auto files = autoFiles(frame);
  return files ? cv::imread(files->first.string(), cv::IMREAD_GRAYSCALE) : cv::Mat();
}

cv::Mat ReviewQueue::autoConfidence(int frame) const {
  const auto files = autoFiles(frame);
  return files ? cv::imread(files->second.string(), cv::IMREAD_GRAYSCALE) : cv::Mat();
}

std::optional<FrameDoubt> ReviewQueue::doubtOf(int frame) const {
  const auto it = m_position.find(frame);
  if (it == m_position.end()) return std::nullopt;
  return m_queue[it->second];
}

int ReviewQueue::step(int current, int direction) {
  if (m_queue.empty()) return -1;
  const auto it = m_position.find(current);
  std::size_t i;
  if (current == m_visited && it != m_position.end()) {
    // On the frame last jumped to: its neighbour in the queue.
    if (direction > 0 && it->second + 1 >= m_queue.size()) return -1;
    if (direction < 0 && it->second == 0) return -1;
    i = direction > 0 ? it->second + 1 : it->second - 1;
  } else if (direction > 0) {
    // It left the queue (accepted, painted), or the user went elsewhere:
    // resume at the place last visited, now held by the frame that moved up.
    i = std::min(m_cursor, m_queue.size() - 1);
  } else {
    if (m_cursor == 0) return -1;
    i = std::min(m_cursor, m_queue.size()) - 1;
  }
  m_cursor = i;
  m_visited = m_queue[i].frame;
  return m_visited;
}

}  // namespace digihead
