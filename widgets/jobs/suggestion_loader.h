#pragma once

#include <QObject>
#include <QPointer>
#include <QString>
#include <memory>
#include <string>

#include "drive/drive.h"
#include "views/movement_frame_view.h"

namespace digihead {

class JobRunner;

/// Runs the movement detector on the shown frame t and t−lag off the GUI
/// thread, for the movement-dot pane's suggestion with its point vectors
/// (inliers and rejected outliers, thesis Figures 9, 25, 27). A drive-wide
/// detection keeps only estimates (vectors for 100,000 frames would be
/// gigabytes), so the vectors of the frame on screen are computed here, with
/// the drive run's decoding and options — the estimate is the base detector's
/// drive run's (a calibrated run, klt-cal, rescales it; MainWindow shows that).
///
/// A JobRunner lane with its own clone of the drive's frames; the latest
/// request wins (stepping quickly never builds a backlog, and a frame the
/// user has left never gets its vectors delivered).
/// suggestionReady() / suggestionFailed() arrive on the GUI thread.
class SuggestionLoader : public QObject {
  Q_OBJECT
 public:
  explicit SuggestionLoader(JobRunner* jobs, QObject* parent = nullptr);
  ~SuggestionLoader() override;

  /// Detects with `method` ("klt", "thesis") on `drive` from now on, reading
  /// a clone of `frames` (the window's already-open source: no second
  /// directory scan on the GUI thread); forgets queued work.
  void setDrive(const Drive& drive, const FrameSource& frames, const std::string& method);
  void clear();
  /// Asks for frame t's suggestion, superseding the one asked for before.
  void request(int frame);
  /// Nothing queued, running or waiting to be delivered (tests).
  bool idle() const;
  std::string method() const;

 signals:
  void suggestionReady(int frame, const digihead::MovementSuggestion& suggestion);
  void suggestionFailed(int frame, const QString& message);

 private:
  struct Context;

  QPointer<JobRunner> m_jobs;  // the window may delete its runner before the loader
  int m_lane = 0;
  std::shared_ptr<Context> m_context;  // shared with the request running
};

}  // namespace digihead
