#pragma once

#include <QMainWindow>
#include <QMessageBox>
#include <QThreadPool>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>

#include "drive/accel_stream.h"
#include "drive/drive.h"
#include "drive/frame_cache.h"
#include "movement/movement_classifier.h"

class QLabel;
class QTabWidget;
class QDockWidget;
class QUndoGroup;
class QMenu;
class QMimeData;

namespace digihead {

class AccelPane;
class CrayonPane;
class FrameView;
class JobRunner;
class JobStatusWidget;
class MovementPane;
class TimelineWidget;
class WorkbenchActions;
class WorkbenchSettings;

/// The workbench's main window: opens a drive (menu, recent drives, drag and
/// drop, command line), walks its frames with the timeline and the keyboard,
/// and hosts the panes — movement dots and crayon regions as tabs, the
/// accelerometer as a dock — with background jobs in the status bar.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  /// Asks what to do with unsaved region work; returns Save, Discard or Cancel.
  using UnsavedPrompt = std::function<QMessageBox::StandardButton(const QString& question)>;

  /// @param settings if null, the user's settings (QSettings defaults) are used
  explicit MainWindow(WorkbenchSettings* settings = nullptr, QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Opens a drive; on failure shows an error dialog (unless `quiet`) and returns false,
  /// leaving the previous drive open.
  bool openDrive(const QString& dir, bool quiet = false);
  int currentFrame() const { return m_frame; }
  void showFrame(int frame);
  const Drive* drive() const { return m_drive ? &*m_drive : nullptr; }
  QString lastError() const { return m_lastError; }

  /// The image view of frame t (movement pane).
  FrameView* frameView() const;
  MovementPane* movementPane() const { return m_movement; }
  CrayonPane* crayonPane() const { return m_crayon; }
  AccelPane* accelPane() const { return m_accel; }
  TimelineWidget* timeline() const { return m_timeline; }
  JobRunner* jobs() const { return m_jobs; }
  JobStatusWidget* jobStatus() const { return m_jobStatus; }
  WorkbenchActions* actions() const { return m_actions; }
  WorkbenchSettings* settings() const { return m_settings; }
  QTabWidget* tabs() const { return m_tabs; }
  QString statusText() const;

  /// Shows the movement (0) or regions (1) tab.
  void showPane(int index);
  /// Saves a PNG of each pane (movement.png, regions.png, accelerometer.png,
  /// window.png) into `dir`; returns the files written.
  QStringList grabPanes(const QString& dir);

  void setUnsavedPrompt(UnsavedPrompt p) { m_unsavedPrompt = std::move(p); }

 protected:
  void closeEvent(QCloseEvent* e) override;
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;

 private:
  void createMenus();
  void wireActions();
  void chooseDrive();
  void rebuildRecentMenu();
  void step(int frames);
  void jumpAnnotated(int direction);
  void applySettings();
  void updateMarkers();
  void updateStatus();
  void loadAccelerometer();
  void reportError(const QString& message);
  bool resolveUnsaved();
  void prefetchAround(int frame);
  void stopPrefetch();
  static QString driveDirOf(const QMimeData* mime);

  WorkbenchSettings* m_settings;
  WorkbenchActions* m_actions = nullptr;
  QUndoGroup* m_undoGroup = nullptr;
  JobRunner* m_jobs = nullptr;
  JobStatusWidget* m_jobStatus = nullptr;
  QMenu* m_recentMenu = nullptr;

  std::optional<Drive> m_drive;
  std::unique_ptr<FrameCache> m_cache;
  MovementClassifier m_classifier;
  QTabWidget* m_tabs = nullptr;
  MovementPane* m_movement = nullptr;
  CrayonPane* m_crayon = nullptr;
  AccelPane* m_accel = nullptr;
  QDockWidget* m_accelDock = nullptr;
  TimelineWidget* m_timeline = nullptr;
  QLabel* m_frameLabel = nullptr;
  QLabel* m_classLabel = nullptr;
  int m_frame = 0;
  int m_accelJob = 0;
  QString m_lastError;
  UnsavedPrompt m_unsavedPrompt;
  // Decodes the frames a step is likely to ask for next into m_cache, so
  // stepping shows cached frames. Declared after m_cache: destroyed (and
  // waited for) before it.
  QThreadPool m_prefetchPool;
  std::shared_ptr<std::atomic<int>> m_prefetchGeneration = std::make_shared<std::atomic<int>>(0);
};

}  // namespace digihead
