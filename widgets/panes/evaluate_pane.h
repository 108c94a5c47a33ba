#pragma once

#include <QColor>
#include <QImage>
#include <QPointF>
#include <QPointer>
#include <QWidget>
#include <memory>
#include <map>
#include <optional>

#include "eval/sweep.h"
#include "eval/sweep_drives.h"

class QComboBox;
class QGroupBox;
class QHBoxLayout;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;
class QTableWidget;
class QTabWidget;
class QTimer;

class QChart;
class QChartView;
class QLineSeries;

namespace digihead {

class FrameView;
class JobRunner;

/// The Evaluate pane, for researchers (thesis 5.3.2, Figures 44–50): pick a
/// train and a test drive (the same one or two), load them once in a
/// background job (SweepData::load reads every mask), then drag the threshold
/// (0.50–0.99) and sub-sample (0.05–1.0) sliders: accuracy and completeness of
/// that point — the mean over the draws, as `digihead-cli sweep` reports it —
/// update while dragging (SweepPointEvaluator: a few sums per move). A second
/// job runs the full sweep behind the Figure 44/46 tables and the chart
/// against the sub-sample rate; the chart against the threshold follows the
/// sub-sample slider. Tables export as CSV, charts as PNG or SVG. The current
/// frame is previewed auto-annotated at the chosen point.
class EvaluatePane : public QWidget {
  Q_OBJECT
 public:
  /// Thresholds (columns) and sub-sample rates (rows) of the Figure 44/46 tables.
  static const std::vector<double>& tableThresholds();
  /// The tables' colour of an accuracy or completeness `v` (0–1): red at ≤ 0.5,
  /// yellow at 0.8, green at ≥ 0.95, linear in between; the same in every table.
  static QColor scoreColor(double v);
  static const std::vector<double>& tableSubsamples();
  /// Sub-sample rates of the chart against the sub-sample rate.
  static const std::vector<double>& chartSubsamples();
  /// Thresholds of the chart against the threshold (0.50 … 0.99 by 0.01).
  static const std::vector<double>& chartThresholds();

  explicit EvaluatePane(QWidget* parent = nullptr);
  ~EvaluatePane() override;

  void setJobRunner(JobRunner* jobs);
  /// Offers `dir` in both drive pickers (the main window's drive, recent drives).
  void addDriveChoice(const QString& dir);
  void setTrainDrive(const QString& dir);
  void setTestDrive(const QString& dir);
  QString trainDrive() const;
  QString testDrive() const;
  /// Mask and class sources (names as `digihead-cli sweep` takes them).
  void setSources(const SweepSources& s);
  SweepSources sources() const;
  void setRepeats(int n);
  void setCellSize(int px);

  /// Loads the chosen drives in a background job (then runs the table sweep);
  /// returns the job id, 0 if no runner or drive.
  int load();
  bool isLoaded() const { return m_points != nullptr; }
  /// The options the live points and the tables are computed with.
  const SweepOptions& options() const { return m_options; }
  const SweepData* data() const { return m_data.get(); }

  QSlider* thresholdSlider() const { return m_thresholdSlider; }
  QSlider* subsampleSlider() const { return m_subsampleSlider; }
  QDoubleSpinBox* thresholdSpin() const { return m_thresholdSpin; }
  QDoubleSpinBox* subsampleSpin() const { return m_subsampleSpin; }
  double threshold() const;
  double subsample() const;
  /// Whether everything shown (point, charts, preview) is for the sliders' current values.
  /// A sub-sample not seen before is drawn in the background; until it
  /// arrives the previous numbers stay, greyed.
  bool isUpToDate() const;
  /// The live point as shown (NaN means n/a).
  double shownAccuracy() const { return m_shownAccuracy; }
  double shownCompleteness() const { return m_shownCompleteness; }
  QString accuracyText() const;
  QString completenessText() const;
  /// GUI-thread time of the last live update (ms): the point itself, and the
  /// deferred part (threshold chart, preview) — for measurements.
  double lastUpdateMs() const { return m_lastUpdateMs; }
  double lastDeferredMs() const { return m_lastDeferredMs; }

  /// Scores the movement detectors (thesis Figure 29: error rate within one
  /// class, exact class, mean pixel error) on the train and test drives'
  /// movement dots (hand annotations, or truth when Gold is truth) in a
  /// background job; returns the job id.
  int scoreMovement();
  QTableWidget* movementTable() const { return m_movementTable; }
  QTableWidget* accuracyTable() const { return m_accuracyTable; }
  QTableWidget* completenessTable() const { return m_completenessTable; }
  const std::optional<SweepResult>& tableResult() const { return m_table; }
  QChartView* thresholdChart() const { return m_thresholdChartView; }
  QChartView* subsampleChart() const { return m_subsampleChartView; }
  /// Both tables as CSV (a block per table: header row of thresholds, a row per rate).
  QString tablesCsv() const;
  /// Why an export may not go to `path` (inside a train or test drive's
  /// annotations/ or truth/, docs/formats.md "Outputs"), or empty if it may.
  QString exportRefusal(const QString& path) const;
  /// False, and nothing written, if the file cannot be written or exportRefusal() refuses it.
  bool exportTablesCsv(const QString& path) const;
  /// Writes a chart as PNG or SVG (by the file's suffix); refused as exportTablesCsv() is.
  bool exportChart(QChartView* chart, const QString& path) const;

  /// The frame previewed: its image, and its movement shift (dot_x − centre_x) if known.
  void setPreviewFrame(int frame, const QImage& image, std::optional<double> shiftX);
  FrameView* preview() const { return m_preview; }
  /// The auto-annotation of the preview frame (CV_8UC1 labels), empty if none.
  const cv::Mat& previewLabels() const { return m_previewLabels; }

 signals:
  void loaded();
  /// The point for the current slider values is shown.
  void pointShown();
  void tablesReady();
  void movementScored();
  void loadFailed(const QString& message);

 private:
  struct DrawResult {
    SweepPointEvaluator::Draws draws;
    QList<QPointF> accuracy, completeness;  // the curve against the threshold (%), from the same draws
  };
  /// The constructor's parts, each creating its widgets (members included):
  /// drives and sources with Load; the live point (threshold, sub-sample,
  /// the two figures); the two charts; the accuracy, completeness and
  /// movement tables; the export buttons.
  QGroupBox* buildDrivesBox();
  QGroupBox* buildPointBox();
  void buildCharts();
  /// "At sub-sample rate 0.10" / "At threshold 0.90"; nullopt: nothing loaded.
  static QString thresholdChartTitle(std::optional<double> subsample);
  static QString subsampleChartTitle(std::optional<double> threshold);
  QTabWidget* buildTables();
  QHBoxLayout* buildExportButtons();
  /// The controls and preview on the left (scrolling), charts, tables and exports on the right.
  void layOut(QGroupBox* drives, QGroupBox* point, QTabWidget* tables, QHBoxLayout* buttons);
  /// Shows why an export to `path` is refused; true if it is.
  bool warnIfRefused(const QString& path);
  void updatePoint();
  void updateDeferred();
  void requestDraws(double subsample);
  void drawsArrived(double rate, const std::shared_ptr<DrawResult>& result);
  void stopDrawing();
  void updateThresholdChart();
  void updateSubsampleChart();
  void updatePreview();
  void fillTables();
  void startTableSweep();
  void browse(QComboBox* box);

  QPointer<JobRunner> m_jobs;  // the window may delete its runner before its panes
  SweepOptions m_options;
  std::shared_ptr<const SweepData> m_data;
  std::shared_ptr<SweepPointEvaluator> m_points;  // shared with the draws being made
  std::optional<SweepResult> m_table;
  int m_loadJob = 0, m_tableJob = 0, m_generation = 0;

  QComboBox* m_train;
  QComboBox* m_test;
  QComboBox* m_trainMasks;
  QComboBox* m_trainClasses;
  QComboBox* m_gold;
  QComboBox* m_testFrames;
  QComboBox* m_testClasses;
  QSpinBox* m_repeats;
  QSpinBox* m_cell;
  QPushButton* m_loadButton;
  QLabel* m_dataInfo;
  QSlider* m_thresholdSlider;
  QSlider* m_subsampleSlider;
  QDoubleSpinBox* m_thresholdSpin;
  QDoubleSpinBox* m_subsampleSpin;
  QLabel* m_accuracy;
  QLabel* m_completeness;
  double m_shownAccuracy = 0, m_shownCompleteness = 0;
  double m_lastUpdateMs = 0, m_lastDeferredMs = 0;
  bool m_pointCurrent = false;
  QTimer* m_deferred = nullptr;  // charts and preview after the queued slider events
  // A lane of the runner draws sub-samples for rates not cached yet; only the
  // latest request waits behind the running one (drags skip the rates in between).
  int m_drawLane = 0;
  std::map<std::int64_t, std::pair<QList<QPointF>, QList<QPointF>>> m_curves;  // by rate (millionths)
  double m_drawingRate = -1;
  std::optional<double> m_pendingRate;
  std::int64_t m_chartRate = -2;  // sub-sample (millionths) the threshold chart was drawn for
  QChart* m_thresholdChart;
  QChart* m_subsampleChart;
  QChartView* m_thresholdChartView;
  QChartView* m_subsampleChartView;
  QLineSeries* m_tAcc;
  QLineSeries* m_tComp;
  QLineSeries* m_tMarker;
  QLineSeries* m_sAcc;
  QLineSeries* m_sComp;
  QLineSeries* m_sMarker;
  QTableWidget* m_accuracyTable;
  QTableWidget* m_completenessTable;
  QTableWidget* m_movementTable;
  int m_movementJob = 0;
  FrameView* m_preview;
  QLabel* m_previewInfo;
  QImage m_previewImage;
  QImage m_previewBase;  // m_previewImage as RGB32, converted once per frame
  int m_previewFrame = -1;
  std::optional<double> m_previewShift;
  cv::Mat m_previewLabels;
};

}  // namespace digihead
