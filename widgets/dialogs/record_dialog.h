#pragma once

#include <QDialog>
#include <QPointer>
#include <memory>

#include "record/drive_recorder.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTimer;

namespace digihead {

class FrameView;
class JobRunner;

/// The Record action (thesis 3.1): records a new drive live from a camera
/// (device index, video file, URL or GStreamer pipeline) and an optional
/// accelerometer stream, with a live preview and counters. The recorder runs
/// its own threads (core DriveRecorder); the dialog only polls it at 10 Hz, so
/// the GUI thread never waits on the camera or the disk — stopping (which
/// flushes the frames still queued for writing) runs in a lane of the job
/// runner, never behind a batch job. When
/// the recording is final, recorded() offers the new drive to the main window.
class RecordDialog : public QDialog {
  Q_OBJECT
 public:
  explicit RecordDialog(JobRunner* jobs, QWidget* parent = nullptr);
  ~RecordDialog() override;

  void setCamera(const QString& camera);
  void setAccelerometer(const QString& path);
  void setOutput(const QString& dir);
  void setFps(double fps);
  void setDuration(double seconds);

  /// Starts recording with the fields' values; false (and the error shown) if it cannot start.
  bool start();
  /// Stops and finalises the drive; emits recorded().
  void stop();
  bool isRecording() const { return m_recorder != nullptr; }
  QString statusText() const;
  FrameView* preview() const { return m_preview; }
  /// The last statistics seen.
  const RecordStats& lastStats() const { return m_stats; }

 signals:
  /// A drive was recorded into `dir` (it is complete and can be opened).
  void recorded(const QString& dir);

 private:
  void poll();
  void finishStop();

  QPointer<JobRunner> m_jobs;  // the window may delete its runner before the dialog
  int m_stopLane = 0;
  std::shared_ptr<DriveRecorder> m_recorder;  // shared with its stop() while that runs
  bool m_stopping = false;
  RecordStats m_stats;
  QString m_out;
  QLineEdit* m_camera;
  QLineEdit* m_accel;
  QLineEdit* m_outEdit;
  QDoubleSpinBox* m_fps;
  QDoubleSpinBox* m_duration;
  QCheckBox* m_video;
  QPushButton* m_startStop;
  QLabel* m_status;
  FrameView* m_preview;
  QTimer* m_poll;
};

}  // namespace digihead
