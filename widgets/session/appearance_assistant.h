#pragma once

#include <QObject>
#include <QPointer>
#include <QString>
#include <QTimer>
#include <functional>
#include <memory>
#include <optional>

#include <opencv2/core/mat.hpp>

#include "appearance/appearance_model.h"
#include "appearance/appearance_training.h"
#include "drive/drive.h"
#include "movement/movement_classifier.h"

namespace digihead {

class JobRunner;

/// The workbench's interactive appearance classifier (issue 11, after
/// Crayons): the user paints a few strokes, the classifier retrains in the
/// background on what is painted — the current frame's unsaved strokes plus
/// the nearest frames with saved masks — and its prediction for the frame
/// appears as a faint overlay; the user paints corrections and it retrains.
///
/// Retraining waits for a pause in the painting (retrainDelay()), runs as a
/// cancellable job on the window's JobRunner (never on the GUI thread), and a
/// newer request cancels an older one. Showing another frame predicts with
/// the model already trained (no retrain). Only painted pixels ever become
/// training labels (trainAppearance → blockTrainingLabels).
class AppearanceAssistant : public QObject {
  Q_OBJECT
 public:
  /// Gives each frame's movement class (the window's dot or detection).
  using ClassOf = std::function<MovementClass(int frame)>;

  AppearanceAssistant(JobRunner* jobs, QObject* parent = nullptr);
  ~AppearanceAssistant() override;

  /// The open drive (none: idle). Forgets the model.
  void setDrive(std::optional<Drive> drive, ClassOf classOf);
  void setEnabled(bool on);
  bool isEnabled() const { return m_enabled; }
  /// ThresholdRule of the prediction (≥ T safe, ≤ 1 − T unsafe, else unsure).
  void setThreshold(double t) { m_threshold = t; }
  double threshold() const { return m_threshold; }
  void setRetrainDelay(int ms) { m_delay.setInterval(ms); }
  int retrainDelay() const { return m_delay.interval(); }
  /// Saved masks of other frames used besides the current one (nearest first).
  void setNeighbourFrames(int n) { m_neighbours = n; }
  AppearanceOptions& options() { return m_options; }

  /// The painting of `frame` changed: retrain after the delay.
  void paintingChanged(int frame, const cv::Mat& mask);
  /// `frame` is now shown (with its mask): predict with the current model.
  void frameShown(int frame, const cv::Mat& mask);

  /// Learn from corrections after an Annotate Drive with the classifier:
  /// retrains on the drive's saved hand masks (every one, spread evenly over
  /// the drive beyond kRelearnFrames) in the background, whether or not
  /// Assist is on; relearnFinished() follows. Returns the job's id, 0 when no
  /// drive is open.
  int relearnFromDrive();
  /// The most hand frames a relearn trains on: about 4 s of training.
  static constexpr int kRelearnFrames = 50;

  bool hasModel() const { return m_model != nullptr; }
  const AppearanceModel* model() const { return m_model.get(); }
  /// Retrains finished since setDrive() (tests, status).
  int trainCount() const { return m_trained; }
  /// A retrain or prediction is waiting or running.
  bool busy() const { return m_delay.isActive() || m_job != 0; }
  const AppearanceTrainingStats& lastStats() const { return m_stats; }
  double lastTrainSeconds() const { return m_trainSeconds; }

 signals:
  /// The prediction for `frame` (CV_8UC1 RegionLabel, frame size).
  void predictionReady(int frame, const cv::Mat& labels);
  /// What the assistant is doing, for the pane's info line.
  void statusChanged(const QString& text);
  /// A relearnFromDrive() ended: `ok` with the new model in place, else why not.
  void relearnFinished(bool ok, const QString& message);

 private:
  void start(bool retrain);

  QPointer<JobRunner> m_jobs;  // the window may delete its runner before the assistant
  std::optional<Drive> m_drive;
  ClassOf m_classOf;
  bool m_enabled = false;
  double m_threshold = 0.9;
  int m_neighbours = 6;
  AppearanceOptions m_options;
  QTimer m_delay;
  int m_frame = -1;
  cv::Mat m_mask;  // the frame's current painting (a copy)
  std::shared_ptr<const AppearanceModel> m_model;
  int m_job = 0;
  int m_relearnJob = 0;
  int m_generation = 0;
  int m_trained = 0;
  AppearanceTrainingStats m_stats;
  double m_trainSeconds = 0;
};

}  // namespace digihead
