#pragma once

#include <QObject>
#include <QString>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "drive/drive_lock.h"
#include "drive/frame_cache.h"
#include "drive/unreadable_frames.h"
#include "movement/annotation_schedule.h"
#include "movement/movement_calibration.h"
#include "movement/movement_classifier.h"
#include "movement/movement_estimate.h"
#include "pgrid/frame_classes.h"

class QTimer;

namespace digihead {

class JobRunner;

/// A drive read and checked but not yet the session's, so a drive that
/// cannot be opened is refused before any pane changes.
struct PendingDrive {
  Drive drive;
  std::unique_ptr<FrameCache> frames;
  std::optional<DriveLock> lock;
  MovementDots dots;      ///< annotations/movement.csv as load() read it
  bool reopened = false;  ///< the session's drive again: it keeps the lock it holds
};

/// The open drive and what the workbench knows about it: its frames and lock,
/// the hand movement dots (their one owner: the movement pane edits them
/// here, every change saved at once), the drive-wide movement detection with
/// its calibration, and the thesis's sampling schedule. Panes observe it
/// (driveOpened(), detectionChanged(), movementDotsChanged(),
/// annotationsChanged()); the main window only shows what it says. Detection,
/// its refits and reloading the kept detection run on the given JobRunner.
class DriveSession : public QObject {
  Q_OBJECT
 public:
  explicit DriveSession(JobRunner* jobs, QObject* parent = nullptr);
  ~DriveSession() override;

  /// Opens `dir` and reads its frames and annotations/movement.csv (a
  /// malformed file is reported here). @throws std::exception on failure
  PendingDrive load(const QString& dir) const;
  /// Takes the pending drive's lock (a reopened drive keeps the session's).
  /// @param force take it even from another live workbench
  /// @return who holds it, if another live workbench does and `force` is false
  /// @throws std::exception if the folder cannot be locked (read-only): open it unlocked
  std::optional<QString> lock(PendingDrive& pending, bool force) const;
  /// Makes `pending` the session's drive: the previous drive's detection is
  /// dropped (its jobs cancelled) and its lock released; emits driveOpened().
  void adopt(PendingDrive pending);
  /// Reloads the detection kept in the drive's cache/ by an earlier
  /// detectMovement(), in a job, if it is still valid for the drive's frames
  /// and the method. The window calls it while the panes follow the new
  /// drive, so its job is queued where it always was (after the review
  /// queue's, before the accelerometer's).
  void loadKeptDetection();
  /// Lets another workbench open the drive (on closing).
  void releaseLock();

  bool isOpen() const { return m_frames != nullptr; }
  const Drive* drive() const { return m_drive ? &*m_drive : nullptr; }
  /// The open drive's frames. Only while isOpen().
  const FrameSource& frames() const { return m_frames->source(); }
  AnnotationStore annotations() const { return AnnotationStore(m_drive->annotationsDir()); }

  /// The class bands (from the settings) every class the session gives uses.
  void setClassifier(const MovementClassifier& c) { m_classifier = c; }
  const MovementClassifier& classifier() const { return m_classifier; }
  /// The open drive's hand movement dots (read when it opened; none while no drive is open).
  const MovementDots& movementDots() const { return m_dots; }
  /// Places or replaces the dot of `dot.frame` and saves movement.csv at once
  /// (atomically; a failure emits saveFailed() and the dot stays). A
  /// calibrated detection is refitted on the dots once they pause. Emits
  /// movementDotsChanged() and annotationsChanged(). Ignored while no drive is open.
  void setMovementDot(const MovementDot& dot);
  /// Removes the dot of `frame`, saving and emitting as setMovementDot() does;
  /// false (and nothing emitted) if it had none.
  bool removeMovementDot(int frame);
  /// Region masks were saved or imported. Emits annotationsChanged().
  void masksChanged() { emit annotationsChanged(); }

  /// Runs the movement detector over the whole drive in a background job.
  /// Returns the job id (0: no drive). `method` is any visual method:
  /// "klt-cal" (the default) is klt recalibrated from the drive's hand dots
  /// (the same as klt until there are some), "klt", "thesis", "thesis-cal". A
  /// calibrated method keeps the base detector's estimates and refits its
  /// gains whenever the dots change, so each dot placed sharpens the
  /// suggestions without detecting again. The detection is also kept in the
  /// drive's cache/ (detection_DETECTOR.csv, `digihead-cli detect --out`'s
  /// format, with a key of the frames it saw) and reloaded when the drive
  /// opens again while that key still matches.
  int detectMovement(const std::string& method = "klt-cal");
  /// The method of the last detectMovement() (its detector draws the shown frame's point vectors).
  const std::string& detectionMethod() const { return m_detectMethod; }
  /// Detected movement per frame (after detectMovement()).
  const std::map<int, MovementEstimate>& detectedMovement() const { return m_detected; }
  /// The gains behind the detection of a calibrated method (fitted on all the
  /// dots at the time); none for a plain detector or before a detection.
  const std::optional<MovementCalibration>& detectionCalibration() const { return m_detectionCalibration; }
  /// How many times the calibrated detection has been refitted (tests).
  int recalibrations() const { return m_recalibrations; }
  /// Uses these estimates as the detection (tests; a detection loaded elsewhere). Emits detectionChanged().
  void setDetectedMovement(const std::vector<MovementEstimate>& estimates);

  /// The frame's shift (dot_x − centre_x): the hand dot, else the detection, else none.
  std::optional<double> shiftOf(int frame) const;
  /// Every frame's shift as shiftOf() gives it (frames with neither are absent).
  FrameShifts frameShifts() const;
  /// Horizontal content shift (frame px) between two frames, from the detection (shiftX / lag per frame).
  double shiftBetween(int from, int to) const;
  /// Frames the sampling schedule still asks for: movement dots, or region masks.
  std::vector<int> framesDue(bool regions) const;

 signals:
  /// Another drive (or the same one again) is now the session's.
  void driveOpened();
  /// detectMovement() was given another method (before its job starts).
  void detectionMethodChanged();
  /// The detection changed (a new one or a refit; opening a drive clears it before driveOpened()).
  void detectionChanged();
  /// The hand dot of `frame` was placed, moved or removed (followed by annotationsChanged()).
  void movementDotsChanged(int frame);
  /// Hand dots or region masks changed.
  void annotationsChanged();
  /// Saving the movement dots failed; the message names the file.
  void saveFailed(const QString& message);
  /// Something to tell the user in the status bar.
  void message(const QString& text, int timeoutMs);
  /// A job failed; the message says why.
  void failed(const QString& message);

 private:
  void recalibrateDetection();
  /// Saves the dots and tells the observers that `frame`'s dot changed.
  void movementDotChanged(int frame);
  /// " — skipped 2 unreadable frames: 12, 40" for the status bar; empty if none was skipped.
  static QString skippedFramesNote(const UnreadableFrames& unreadable);

  JobRunner* m_jobs;
  std::optional<Drive> m_drive;
  std::optional<DriveLock> m_lock;  // so two workbenches do not edit one drive
  std::unique_ptr<FrameCache> m_frames;
  MovementClassifier m_classifier;
  MovementDots m_dots;
  AnnotationSchedule m_schedule;
  std::map<int, MovementEstimate> m_detected;
  std::string m_detectMethod = "klt-cal";
  int m_detectJob = 0;
  // A calibrated detection: the base detector's estimates, refitted on the
  // dots (debounced, in a job) each time they change. Immutable once
  // detected, so each refit's job shares it instead of copying it.
  std::shared_ptr<const std::vector<MovementEstimate>> m_detectedBase;
  std::optional<MovementCalibration> m_detectionCalibration;
  QTimer* m_recalibrateTimer = nullptr;
  int m_recalibrateJob = 0;
  int m_recalibrations = 0;
  QString m_skippedNote;  // the last detection's skipped frames, shown with each refit
};

}  // namespace digihead
