#pragma once

#include <QObject>
#include <QString>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "drive/drive.h"
#include "views/movement_frame_view.h"

namespace digihead {

/// Runs the movement detector on the shown frame t and t−lag off the GUI
/// thread, for the movement-dot pane's suggestion with its point vectors
/// (inliers and rejected outliers, thesis Figures 9, 25, 27). A drive-wide
/// detection keeps only estimates (vectors for 100,000 frames would be
/// gigabytes), so the vectors of the frame on screen are computed here, with
/// the drive run's decoding and options — the estimate is the base detector's
/// drive run's (a calibrated run, klt-cal, rescales it; MainWindow shows that).
///
/// One worker thread with its own clone of the drive's frames; the latest
/// request replaces any queued one (stepping quickly never builds a backlog).
/// suggestionReady() / suggestionFailed() arrive on the GUI thread.
class SuggestionLoader : public QObject {
  Q_OBJECT
 public:
  explicit SuggestionLoader(QObject* parent = nullptr);
  ~SuggestionLoader() override;

  /// Detects with `method` ("klt", "thesis") on `drive` from now on, reading
  /// a clone of `frames` (the window's already-open source: no second
  /// directory scan on the GUI thread); forgets queued work.
  void setDrive(const Drive& drive, const FrameSource& frames, const std::string& method);
  void clear();
  /// Asks for frame t's suggestion, replacing a queued request.
  void request(int frame);
  /// Nothing queued or running (tests).
  bool idle() const;
  std::string method() const;

 signals:
  void suggestionReady(int frame, const digihead::MovementSuggestion& suggestion);
  void suggestionFailed(int frame, const QString& message);

 private:
  struct Context;
  void run();

  mutable std::mutex m_mutex;
  std::condition_variable m_wake;
  std::shared_ptr<Context> m_context;
  std::optional<int> m_wanted;
  int m_generation = 0;
  bool m_busy = false;
  bool m_stop = false;
  std::thread m_worker;  // last: starts after the members it uses
};

}  // namespace digihead
