#pragma once

#include <QImage>
#include <QMainWindow>
#include <QMessageBox>
#include <atomic>
#include <functional>
#include <memory>
#include <map>
#include <optional>

#include "annotate/frame_annotator.h"
#include "drive/accel_stream.h"
#include "drive/drive.h"
#include "session/drive_session.h"

class QLabel;
class QTabWidget;
class QDialog;
class QDockWidget;
class QUndoGroup;
class QMenu;
class QMimeData;
class QTimer;

namespace digihead {

class AccelPane;
class CrayonPane;
class EvaluatePane;
class GridsPane;
class FrameLoader;
class SuggestionLoader;
class AppearanceAssistant;
struct MovementSuggestion;
class FrameView;
class JobRunner;
class JobStatusWidget;
class MovementPane;
class RecordDialog;
class ShortcutSheet;
class LabelExportDialog;
class LabelImportDialog;
struct LabelExportParams;
struct LabelImportParams;
class ReviewQueue;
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
  /// leaving the previous drive open. Unsaved region painting is asked about
  /// as on closing (the unsaved prompt; Cancel keeps the drive open and
  /// returns false); quiet without a prompt set saves it.
  bool openDrive(const QString& dir, bool quiet = false);
  int currentFrame() const { return m_frame; }
  /// Makes `frame` current. Frames are decoded off the GUI thread: the panes
  /// keep showing the previous frame until the new one arrives (framePending()),
  /// then frameShown() is emitted. Cached frames show at once.
  void showFrame(int frame);
  /// The frame the panes show (differs from currentFrame() while a decode is pending).
  int shownFrame() const { return m_shownFrame; }
  bool framePending() const;
  /// Runs the event loop until the current frame is shown (tests, grabs); false on timeout.
  bool waitForFrame(int timeoutMs = 5000);
  FrameLoader* frameLoader() const { return m_loader; }
  SuggestionLoader* suggestionLoader() const { return m_suggester; }
  AppearanceAssistant* appearanceAssistant() const { return m_assistant; }
  const Drive* drive() const;
  QString lastError() const { return m_lastError; }

  /// The image view of frame t (movement pane).
  FrameView* frameView() const;
  MovementPane* movementPane() const { return m_movement; }
  CrayonPane* crayonPane() const { return m_crayon; }
  AccelPane* accelPane() const { return m_accel; }
  GridsPane* gridsPane() const { return m_grids; }
  EvaluatePane* evaluatePane() const { return m_evaluate; }
  TimelineWidget* timeline() const { return m_timeline; }
  JobRunner* jobs() const { return m_jobs; }
  JobStatusWidget* jobStatus() const { return m_jobStatus; }
  WorkbenchActions* actions() const { return m_actions; }
  WorkbenchSettings* settings() const { return m_settings; }
  /// The Record dialog (created on first use); a finished recording is opened.
  RecordDialog* recordDialog();
  /// File ▸ Export / Import Labels… dialogs (created on first use, for the open drive);
  /// accepting one starts startLabelExport / startLabelImport.
  LabelExportDialog* labelExportDialog();
  LabelImportDialog* labelImportDialog();
  /// Runs an export on the job runner (progress and cancel in the status bar).
  /// Returns the job id.
  int startLabelExport(const LabelExportParams& p);
  /// Saves the current mask, then imports into the open drive on the job
  /// runner (the workbench holds the drive's lock); the timeline's marks and
  /// the current mask are reloaded when it ends. Returns the job id (0: no drive).
  int startLabelImport(const LabelImportParams& p);
  QTabWidget* tabs() const { return m_tabs; }
  QString statusText() const;

  /// Pane tabs, in order.
  enum Pane { kMovementPane = 0, kRegionsPane = 1, kGridsPane = 2, kEvaluatePane = 3 };
  /// Shows a tab (Pane).
  void showPane(int index);

  /// The open drive, its detection and annotations (what the panes show).
  DriveSession* session() const { return m_session; }
  /// Goes to the next frame due for the current pane's kind of annotation; false if none is left.
  bool goToNextDue();
  QString guidanceText() const;
  /// Fills the region mask with the grid suggestion for this frame's class (Grids pane's set, threshold 0.9).
  bool startMaskFromGrid();
  /// Saves a PNG of each pane (movement.png, regions.png, accelerometer.png,
  /// timeline.png, grids.png, evaluate.png, window.png) into `dir`, at most
  /// 960 px wide with an 8-bit palette; returns the files written.
  QStringList grabPanes(const QString& dir);

  /// The drive's auto-annotations and review queue (issue 25's loop).
  ReviewQueue* reviewQueue() const { return m_review; }
  /// Annotate Drive: auto-annotates every frame into DRIVE/auto with the
  /// Grids pane's set (Grid, its cell size, threshold 0.9) or the Classifier
  /// Assist model (Classifier; Combined when the model holds grids), each
  /// frame's class from its dot, else the detection, else Center. Returns the
  /// job id; 0 (and why, in the status bar) if that annotator is not ready.
  int annotateDrive(Annotator kind);
  /// The annotators annotateDrive() can run now.
  std::vector<Annotator> availableAnnotators() const;
  /// Accept Auto Mask: the shown frame's auto mask becomes its hand mask
  /// (one undo step, then saved as Save does); false if it has none or already has a hand mask.
  bool acceptAutoMask();
  /// Next (direction > 0) / previous doubtful frame of the review queue, on
  /// the Regions pane; false (and a status message) if there is none.
  bool goToDoubtful(int direction);
  /// Propagate (Edit ▸ Propagate…): saves the shown frame's mask, then, as a
  /// job, carries it over the next `count` frames by the detection (core
  /// propagateMask()) and saves each as that frame's hand mask the way Save
  /// does. Stops before a frame with a hand mask (never replaced) and at the
  /// drive's end or a missing frame; a cancel keeps the whole files written.
  /// The status bar says how many frames got a mask and why it stopped.
  /// Returns the job id; 0 (and why, in the status bar) without a painted
  /// mask, a detection, or while a propagation runs.
  int propagateMask(int count);

  void setUnsavedPrompt(UnsavedPrompt p) { m_unsavedPrompt = std::move(p); }

 signals:
  /// The panes now show `frame` (after showFrame(), once its images are decoded).
  void frameShown(int frame);

 protected:
  void closeEvent(QCloseEvent* e) override;
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;

 private:
  void createMenus();
  /// openDrive()'s steps: read and check the drive, take its lock, settle
  /// unsaved painting, load its annotations into the panes; each false/none
  /// (with the reason shown) leaves the previous drive open.
  std::optional<PendingDrive> readDrive(const QString& dir, bool quiet);
  bool lockDrive(PendingDrive& pending, bool quiet);
  bool resolveUnsavedBeforeOpening(bool quiet);
  /// Cancels the jobs writing into the open drive (Annotate Drive, Propagate,
  /// Import Labels) and waits for them: none may write into a drive the window lets go of.
  void endDriveJobs();
  void setAnnotationStores(const PendingDrive& pending);
  /// The panes onto the session's new drive (driveOpened()).
  void showOpenedDrive();
  /// Offers to restore region painting left unsaved by a crash (not quiet).
  void offerRecovery(bool quiet);
  /// The session's detection into the panes: suggestions, timeline classes, review queue (detectionChanged()).
  void showDetection();
  /// The Keyboard Shortcuts sheet (F1), filled from the window's actions each time it is shown.
  void showShortcutSheet();
  void wireActions();
  void chooseDrive();
  void rebuildRecentMenu();
  void step(int frames);
  void jumpAnnotated(int direction);
  void applySettings();
  void updateMarkers();
  void updateStatus();
  void loadAccelerometer();
  /// The crayon's modes back to their defaults (safe label; fill, hidden overlay and Assist off).
  void resetCrayonModes();
  void refreshFrames();
  void updateSidePanes();
  void updateGuidance();
  void reportError(const QString& message);
  bool resolveUnsaved();
  static QString driveDirOf(const QMimeData* mime);
  /// Shows the review queue's auto mask under the painting when the frame has no hand mask.
  void updateAutoLayer();
  /// Whether `frame` shows an auto layer: it has an auto mask, no hand mask, and the layer is on.
  bool wantsAutoLayer(int frame) const;
  /// Reads and draws `frame`'s auto layer on a lane, then shows it if the frame still is.
  void requestAutoLayer(int frame);
  /// The Annotate Drive action: asks which annotator when more than one is ready.
  void chooseAnnotator();
  /// The Propagate action: asks N (the last N of this session, first 10).
  void choosePropagation();
  /// Why Propagate cannot start now (empty: it can).
  QString propagationBlocker() const;
  void requestSuggestion();
  void applySuggestion(int frame, const MovementSuggestion& s);

  WorkbenchSettings* m_settings;
  WorkbenchActions* m_actions = nullptr;
  QUndoGroup* m_undoGroup = nullptr;
  JobRunner* m_jobs = nullptr;
  JobStatusWidget* m_jobStatus = nullptr;
  QMenu* m_recentMenu = nullptr;

  DriveSession* m_session = nullptr;
  QTabWidget* m_tabs = nullptr;
  MovementPane* m_movement = nullptr;
  CrayonPane* m_crayon = nullptr;
  AccelPane* m_accel = nullptr;
  GridsPane* m_grids = nullptr;
  EvaluatePane* m_evaluate = nullptr;
  QLabel* m_dueLabel = nullptr;
  RecordDialog* m_record = nullptr;
  ShortcutSheet* m_shortcutSheet = nullptr;
  LabelExportDialog* m_labelExport = nullptr;
  LabelImportDialog* m_labelImport = nullptr;
  QImage m_shownImage;
  QDockWidget* m_accelDock = nullptr;
  TimelineWidget* m_timeline = nullptr;
  QLabel* m_frameLabel = nullptr;
  QLabel* m_classLabel = nullptr;
  int m_frame = 0;
  int m_shownFrame = 0;
  int m_accelJob = 0;
  QString m_lastError;
  UnsavedPrompt m_unsavedPrompt;
  FrameLoader* m_loader = nullptr;  // decodes frames off the GUI thread, prefetches neighbours
  SuggestionLoader* m_suggester = nullptr;
  AppearanceAssistant* m_assistant = nullptr;  // the interactive appearance classifier (Classifier Assist)
  std::optional<int> m_vectorFrame;            // the one frame whose suggestion holds vectors
  ReviewQueue* m_review = nullptr;
  int m_propagateCount = 10;
  int m_propagateJob = 0;  // the running propagation's job id, 0 when none
  // The shown frame's auto layer: its two PNGs read and drawn on a lane beside
  // the frame's decode (≈ 10 ms a step kept off the GUI thread).
  int m_autoLane = 0;
  int m_autoLayerFrame = -1;    // the frame m_autoLayer was drawn for (-1: none)
  QImage m_autoLayer;
  int m_autoLayerPending = -1;  // the frame being read on the lane (-1: none)
  std::map<int, int> m_importJobs;  // the running label imports' job ids, by order of start
  int m_nextImport = 0;
};

}  // namespace digihead
