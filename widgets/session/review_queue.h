#pragma once

#include <QObject>
#include <QPointer>
#include <QString>
#include <QTimer>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "annotate/frame_annotator.h"
#include "annotate/review_order.h"
#include "common/progress.h"
#include "drive/drive.h"
#include "pgrid/frame_classes.h"

namespace digihead {

class JobRunner;
struct JobResult;

/// The drive's auto-annotations and the review queue (issue 25's loop): runs
/// Annotate Drive (annotateDrive() with confidence) as a job into the drive's
/// auto/ folder — never annotations/ or truth/ — knows which frames have an
/// auto mask and how much each is doubted, and orders the frames without a
/// hand mask most doubtful first (reviewOrder()). Panes observe changed().
///
/// Files (docs/formats.md, "Auto-annotations"): DRIVE/auto/regions/NNNNNN.png,
/// DRIVE/auto/confidence/NNNNNN.png and DRIVE/auto/summary.json, which marks
/// the folder as the auto run's: a run replaces only files in a folder it (or
/// an earlier run) marked, and refuses an auto/ folder that holds anything else.
class ReviewQueue : public QObject {
  Q_OBJECT
 public:
  static constexpr const char* kSummaryFormat = "digihead-auto-annotations";

  explicit ReviewQueue(JobRunner* jobs, QObject* parent = nullptr);
  ~ReviewQueue() override;

  /// DRIVE/auto.
  static std::filesystem::path autoDir(const Drive& drive) { return drive.dir() / "auto"; }

  /// The open drive (none: idle). Forgets the queue and loads the drive's
  /// earlier auto-annotations in a job; returns its id (0: nothing to load).
  int setDrive(std::optional<Drive> drive);
  /// Annotates every frame of the drive with `annotator`, each frame's class
  /// from `shifts`, in a cancellable job; returns its id (0: no drive, or a run is going).
  /// A cancelled or failed run leaves whole files; the queue then holds what was written.
  int annotate(std::shared_ptr<const FrameAnnotator> annotator, FrameShifts shifts);
  bool running() const { return m_annotateJob != 0; }
  int annotateJob() const { return m_annotateJob; }
  /// Cancels a running Annotate Drive and waits for it, without reporting it:
  /// the drive is being let go of, so nothing may be written into it after
  /// this returns (its last file is written whole).
  void endRun();

  /// Movement confidence per frame (the window's detection): reorders the queue.
  void setMovementConfidence(std::map<int, double> confidence);
  /// Frames with a saved hand mask: they leave the queue, and the others' distance changes.
  void setHandFrames(std::vector<int> frames);
  void setOptions(const ReviewOrderOptions& o);
  const ReviewOrderOptions& options() const { return m_options; }

  /// Learn from corrections: when a frame with an auto mask gets a hand mask
  /// (a correction saved, or Accept) after an auto run, relearnRequested() is
  /// emitted once the saves pause (relearnDelay()); the window rebuilds the
  /// grids or retrains the classifier (lastAnnotator()) and re-annotates, then
  /// calls relearnHandled().
  void setLearnFromCorrections(bool on);
  bool learnsFromCorrections() const { return m_learn; }
  void setRelearnDelay(int ms) { m_relearnTimer.setInterval(ms); }
  int relearnDelay() const { return m_relearnTimer.interval(); }
  /// A relearn waits for the saves to pause.
  bool relearnScheduled() const { return m_relearnTimer.isActive(); }
  bool relearnPending() const { return m_relearnPending; }
  void relearnHandled() { m_relearnPending = false; }
  /// The annotator of this session's last run (none before one).
  std::optional<Annotator> lastAnnotator() const { return m_lastKind; }

  /// Whether the frame has an auto mask (written by a run and listed by it).
  bool hasAuto(int frame) const { return m_evidence.count(frame) != 0; }
  std::size_t autoFrames() const { return m_evidence.size(); }
  /// The frame's auto mask (CV_8UC1 RegionLabel) or confidence (CV_8UC1, 255 = safe); empty if none.
  cv::Mat autoMask(int frame) const;
  cv::Mat autoConfidence(int frame) const;
  /// The files autoMask() and autoConfidence() read, for a reader off the GUI
  /// thread; nullopt when the frame has no auto mask.
  std::optional<std::pair<std::filesystem::path, std::filesystem::path>> autoFiles(int frame) const;

  /// Frames without a hand mask, most doubtful first.
  const std::vector<FrameDoubt>& queue() const { return m_queue; }
  std::optional<FrameDoubt> doubtOf(int frame) const;
  /// The next (direction > 0) or previous doubtful frame in queue order: on
  /// the frame last stepped to, its neighbour in the queue; elsewhere (that
  /// frame left the queue when accepted, or the user moved away) the frame now
  /// at the place last visited — the most doubtful one at first. −1 if none.
  int step(int current, int direction);

 signals:
  /// The auto frames, doubts or queue changed.
  void changed();
  /// Corrections were saved: rebuild what annotated and re-annotate (see setLearnFromCorrections()).
  void relearnRequested();
  /// An annotate run ended: a one-line summary for the status bar.
  void annotateFinished(const QString& message, bool ok);

 private:
  void load();
  void apply(const std::map<int, double>& regionDoubts);
  void reorder();

  QPointer<JobRunner> m_jobs;
  std::optional<Drive> m_drive;
  int m_generation = 0;
  int m_annotateJob = 0;
  int m_loadJob = 0;
  ReviewOrderOptions m_options;
  std::map<int, FrameEvidence> m_evidence;
  std::map<int, double> m_movementConfidence;
  std::vector<int> m_hand;
  std::vector<FrameDoubt> m_queue;
  std::map<int, std::size_t> m_position;  // frame → index in m_queue
  bool m_learn = true;
  bool m_relearnPending = false;
  std::optional<Annotator> m_lastKind;
  QTimer m_relearnTimer;
  std::size_t m_cursor = 0;               // the queue place last stepped to
  int m_visited = -1;                     // the frame last stepped to
};

/// Reads DRIVE/auto: the frames an auto run listed with their region doubt
/// (recomputed from the confidence PNGs when the run did not finish).
/// Runs in a job; exposed for tests.
std::map<int, double> readAutoAnnotations(const std::filesystem::path& autoDir, double unsureBand, const JobControl& job = {});

}  // namespace digihead
