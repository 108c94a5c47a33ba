#pragma once

#include <QImage>
#include <QPointer>
#include <QWidget>
#include <map>
#include <memory>
#include <optional>

#include "eval/sweep_drives.h"
#include "pgrid/grid_comparison.h"
#include "pgrid/pgrid_set.h"

class QComboBox;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QScrollArea;
class QSlider;
class QSpinBox;

namespace digihead {

class FrameView;
class JobRunner;

/// The Grids pane (thesis Figures 36, 41, 53–54): every class's Probability
/// Grid as a red (unsafe) – purple – blue (safe) image with the number of
/// frames behind it, at a chosen cell size; the current frame with its class's
/// grid laid over it; and the comparison of two drives' grids for one class.
/// Grid sets are built from a drive's annotations in a background job
/// (trainPGridSet) or opened from a .pgrids file.
class GridsPane : public QWidget {
  Q_OBJECT
 public:
  explicit GridsPane(QWidget* parent = nullptr);
  ~GridsPane() override;

  void setJobRunner(JobRunner* jobs);
  /// The drive whose grids are built by default (the main window's).
  void setDrive(const QString& dir);
  /// Builds set A (or B, for the comparison) from `dir` in a background job; returns the job id.
  int buildFromDrive(const QString& dir, bool second = false);
  /// Uses a ready set as A or B (tests, a loaded .pgrids file).
  void setGrids(const PGridSet& set, bool second = false);
  const std::optional<PGridSet>& grids() const { return m_a; }
  const std::optional<PGridSet>& comparisonGrids() const { return m_b; }
  /// Mask and class sources of the builds (names as `digihead-cli sweep` takes them).
  void setSources(const SweepSources& s);

  void setCellSize(int px);
  int cellSize() const;
  QSpinBox* cellSpin() const { return m_cell; }
  void setGridMode(GridMode m);

  /// Figure 36's image of class `c`'s effective grid at the cell size (frame
  /// size, BGR colours as renderValues(): blue = safe, red = unsafe, black = no data).
  QImage classImage(MovementClass c) const;
  /// Whether the class thumbnails are still being rendered (off the GUI
  /// thread, in a lane of the job runner: thirteen full-size grids cost the
  /// GUI ~100 ms at 640×480). Without a runner there are no thumbnails.
  bool thumbnailsPending() const { return m_thumbsPending; }
  /// Frames behind class `c`'s own grid.
  std::uint32_t framesBehind(MovementClass c) const;
  /// The caption under a class's image ("Left2 · 14 frames").
  QString classCaption(MovementClass c) const;

  /// The current frame and its shift (dot_x − centre_x) if known: shown with its class's grid.
  void setCurrentFrame(int frame, const QImage& image, std::optional<double> shiftX);
  FrameView* overlayView() const { return m_overlay; }
  void setOverlayOpacity(double opacity);

  /// The comparison of A and B for the chosen class (empty until both are set).
  const std::optional<GridComparison>& comparison() const { return m_comparison; }
  FrameView* comparisonView() const { return m_compareView; }
  void setComparisonClass(MovementClass c);
  void setComparisonThreshold(double t);

 signals:
  void gridsChanged();
  void buildFailed(const QString& message);

 private:
  void rebuildThumbnails();
  void showThumbnails(const std::vector<QImage>& thumbs);
  void updateOverlay();
  void updateComparison();
  /// Thumbnail columns that fit the scroll area's width (at least one).
  int thumbColumnsThatFit() const;
  /// Places the thumbnails in that many columns (a no-op when they already are).
  void layOutThumbnails();
  bool eventFilter(QObject* watched, QEvent* e) override;
  void openFile(bool second);

  QPointer<JobRunner> m_jobs;  // the window may delete its runner before its panes
  int m_thumbLane = 0;         // renders the class thumbnails, the latest set and cell size winning
  QString m_drive;
  SweepSources m_sources;  // frames without a hand dot are classed by the KLT detector, as in the CLI
  GridMode m_mode = GridMode::Thesis;
  std::optional<PGridSet> m_a, m_b;
  std::optional<GridComparison> m_comparison;
  int m_jobA = 0, m_jobB = 0;

  QSpinBox* m_cell;
  QComboBox* m_modeBox;
  QComboBox* m_masksBox;
  QLabel* m_info;
  QGridLayout* m_thumbs;
  QWidget* m_thumbHost;
  QScrollArea* m_thumbScroll;
  std::vector<QLabel*> m_thumbLabels;  // image, caption, image, caption, … in class order
  int m_thumbColumns = 0;              // as laid out; follows the scroll area's width
  FrameView* m_overlay;
  QSlider* m_opacity;
  QLabel* m_overlayInfo;
  FrameView* m_compareView;
  QComboBox* m_compareClass;
  QDoubleSpinBox* m_compareThreshold;
  QLabel* m_compareInfo;
  QImage m_frameImage;
  int m_frame = -1;
  std::optional<double> m_shift;
  std::map<MovementClass, cv::Mat> m_overlayGrids;  // rendered class grids (BGR, frame size) for the overlay
  bool m_thumbsPending = false;
};

}  // namespace digihead
