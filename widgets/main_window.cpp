#include "main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QCoreApplication>
#include <QDir>
#include <QDialog>
#include <QDockWidget>
#include <QInputDialog>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QEventLoop>
#include <QElapsedTimer>
#include <QTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMimeData>
#include <QScreen>
#include <QStatusBar>
#include <QTabWidget>
#include <QThread>
#include <QToolBar>
#include <QUndoGroup>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/core/version.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "actions/workbench_actions.h"
#include "actions/workbench_settings.h"
#include "annotate/mask_propagation.h"
#include "common/image_geometry.h"
#include "dialogs/label_interop_dialog.h"
#include "dialogs/record_dialog.h"
#include "dialogs/shortcut_sheet.h"
#include "jobs/frame_loader.h"
#include "jobs/job_runner.h"
#include "jobs/job_status_widget.h"
#include "jobs/suggestion_loader.h"
#include "movement/calibrated_drive_movement.h"
#include "panes/accel_pane.h"
#include "panes/crayon_pane.h"
#include "panes/evaluate_pane.h"
#include "panes/grids_pane.h"
#include "panes/movement_pane.h"
#include "session/appearance_assistant.h"
#include "session/drive_session.h"
#include "session/mask_propagation_run.h"
#include "session/review_queue.h"
#include "views/counted_text.h"
#include "views/crayon_canvas.h"
#include "views/frame_view.h"
#include "views/image_convert.h"
#include "views/timeline_widget.h"

namespace digihead {

namespace {

// 1280×860 holds the panes side by side; on a smaller screen the window takes
// the screen's available area, so that no control starts off screen (the
// saved geometry, restored after this, is kept on screen by Qt).
QSize initialWindowSize(const QScreen* screen) {
  const QSize preferred(1280, 860);
  return screen ? preferred.boundedTo(screen->availableGeometry().size()) : preferred;
}
constexpr std::size_t kCacheFrames = 64;  // ~60 MB of 640×480 colour frames
/// Accepting a suggestion moves on by the thesis's sampling step while turning.
constexpr int kAcceptStep = 10;
constexpr int kGrabWidth = 960;

}  // namespace

MainWindow::MainWindow(WorkbenchSettings* settings, QWidget* parent)
    : QMainWindow(parent), m_settings(settings ? settings : new WorkbenchSettings(this)) {
  setObjectName("mainWindow");
  setWindowTitle(tr("DigiHead Workbench"));
  setWindowIcon(QIcon(":/icons/digihead.svg"));
  setAcceptDrops(true);
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);

  m_undoGroup = new QUndoGroup(this);
  m_actions = new WorkbenchActions(m_undoGroup, this);
  m_jobs = new JobRunner(this);
  m_loader = new FrameLoader(m_jobs, kCacheFrames, this);
  auto arrived = [this](int f) {
    if (m_session->isOpen() && m_shownFrame != m_frame && (f == m_frame || f == m_frame - m_session->drive()->movementLag()))
      refreshFrames();
  };
  connect(m_loader, &FrameLoader::frameReady, this, arrived);
  connect(m_loader, &FrameLoader::frameFailed, this, [this, arrived](int f, const QString& message) {
    if (f == m_frame) statusBar()->showMessage(message, 10000);
    arrived(f);
  });

  m_assistant = new AppearanceAssistant(m_jobs, this);
  m_review = new ReviewQueue(m_jobs, this);
  m_autoLane = m_jobs->addLane(QStringLiteral("auto layer"));
  m_suggester = new SuggestionLoader(m_jobs, this);
  // After m_jobs, so deleted after it: the runner's destructor waits for the
  // session's jobs, whose callbacks hold the session.
  m_session = new DriveSession(m_jobs, this);
  connect(m_suggester, &SuggestionLoader::suggestionReady, this, &MainWindow::applySuggestion);

  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  m_tabs = new QTabWidget(central);
  m_tabs->setObjectName("paneTabs");
  m_tabs->setDocumentMode(true);
  m_tabs->setFocusPolicy(Qt::NoFocus);
  m_movement = new MovementPane(m_session, m_tabs);
  m_crayon = new CrayonPane(m_tabs);
  m_tabs->addTab(m_movement, QIcon(":/icons/dot.svg"), tr("Movement dots"));
  m_tabs->addTab(m_crayon, QIcon(":/icons/safe.svg"), tr("Regions"));
  m_grids = new GridsPane(m_tabs);
  m_grids->setJobRunner(m_jobs);
  m_evaluate = new EvaluatePane(m_tabs);
  m_evaluate->setJobRunner(m_jobs);
  m_tabs->addTab(m_grids, tr("Grids"));
  m_tabs->addTab(m_evaluate, tr("Evaluate"));
  m_timeline = new TimelineWidget(central);
  m_timeline->setObjectName("timeline");
  layout->addWidget(m_tabs, 1);
  layout->addWidget(m_timeline);
  setCentralWidget(central);

  m_accel = new AccelPane(this);
  m_accelDock = new QDockWidget(tr("Accelerometer"), this);
  m_accelDock->setObjectName("accelDock");
  m_accelDock->setWidget(m_accel);
  addDockWidget(Qt::BottomDockWidgetArea, m_accelDock);

  m_undoGroup->addStack(m_movement->undoStack());
  m_undoGroup->addStack(m_crayon->undoStack());
  m_undoGroup->setActiveStack(m_movement->undoStack());

  m_frameLabel = new QLabel(this);
  m_frameLabel->setObjectName("statusFrame");
  m_classLabel = new QLabel(this);
  m_classLabel->setObjectName("statusClass");
  m_jobStatus = new JobStatusWidget(m_jobs, this);
  m_dueLabel = new QLabel(this);
  m_dueLabel->setObjectName("statusDue");
  m_dueLabel->setToolTip(tr("Frames the thesis's sampling still asks for (every 100th; every 10th while turning). "
                            "N goes to the next one."));
  statusBar()->addWidget(m_frameLabel, 1);
  statusBar()->addPermanentWidget(m_dueLabel);
  statusBar()->addPermanentWidget(m_jobStatus);
  statusBar()->addPermanentWidget(m_classLabel);

  createMenus();
  wireActions();
  applySettings();
  resize(initialWindowSize(screen()));
  restoreGeometry(m_settings->windowGeometry());
  restoreState(m_settings->windowState());
  showPane(0);
  updateStatus();
}

MainWindow::~MainWindow() { m_jobs->removeLane(m_autoLane); }

const Drive* MainWindow::drive() const { return m_session->drive(); }

bool MainWindow::framePending() const { return m_session->isOpen() && m_shownFrame != m_frame; }

void MainWindow::createMenus() {
  WorkbenchActions* a = m_actions;
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(a->openDrive);
  file->addAction(a->recordDrive);
  file->addSeparator();
  file->addAction(a->exportLabels);
  file->addAction(a->importLabels);
  m_recentMenu = file->addMenu(tr("Open &Recent"));
  m_recentMenu->setObjectName("menuRecentDrives");
  file->addSeparator();
  file->addAction(a->saveMask);
  file->addSeparator();
  file->addAction(a->quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(a->undo);
  edit->addAction(a->redo);
  edit->addSeparator();
  edit->addAction(a->deleteDot);
  edit->addAction(a->acceptSuggestion);
  edit->addAction(a->copyPreviousMask);
  edit->addAction(a->carryMask);
  edit->addAction(a->propagateMask);
  edit->addAction(a->startFromGrid);
  edit->addAction(a->acceptPrediction);

  QMenu* nav = menuBar()->addMenu(tr("&Navigate"));
  for (QAction* x : {a->previousFrame, a->nextFrame, a->back10, a->forward10, a->back100, a->forward100, a->firstFrame,
                     a->lastFrame, a->previousAnnotated, a->nextAnnotated})
    nav->addAction(x);
  nav->addSeparator();
  nav->addAction(a->nextDue);

  QMenu* jobs = menuBar()->addMenu(tr("&Jobs"));
  jobs->addAction(a->detectMovement);
  jobs->addSeparator();
  jobs->addAction(a->cancelJobs);

  QMenu* review = menuBar()->addMenu(tr("&Review"));
  review->setObjectName("menuReview");
  for (QAction* x : {a->annotateDrive, a->nextDoubtful, a->previousDoubtful, a->acceptAutoMask, a->showAutoLayer})
    review->addAction(x);
  review->addSeparator();
  review->addAction(a->learnFromCorrections);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(a->showMovementPane);
  view->addAction(a->showRegionsPane);
  view->addAction(a->showGridsPane);
  view->addAction(a->showEvaluatePane);
  view->addAction(m_accelDock->toggleViewAction());
  view->addSeparator();
  view->addAction(a->showBands);
  view->addAction(a->hideOverlay);
  view->addAction(a->resetZoom);

  QMenu* crayon = menuBar()->addMenu(tr("&Crayon"));
  for (QAction* x : {a->toolSafe, a->toolUnsafe, a->toolEraser, a->fillClosedStrokes, a->brushSmaller, a->brushLarger})
    crayon->addAction(x);
  crayon->addSeparator();
  crayon->addAction(a->classifierAssist);
  crayon->addAction(a->acceptPrediction);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(a->shortcutSheet);
  help->addSeparator();
  help->addAction(a->about);

  QToolBar* tools = m_crayon->toolBar();
  for (QAction* x : {a->toolSafe, a->toolUnsafe, a->toolEraser, a->fillClosedStrokes, a->hideOverlay, a->copyPreviousMask,
                     a->carryMask, a->startFromGrid, a->classifierAssist, a->acceptPrediction})
    tools->addAction(x);  // the Review actions live in their menu and keys: the row must fit 1024 px

  // Menu-less actions still need a widget to be active as shortcuts.
  addActions(a->all());
  rebuildRecentMenu();
}

void MainWindow::wireActions() {
  WorkbenchActions* a = m_actions;
  connect(a->openDrive, &QAction::triggered, this, &MainWindow::chooseDrive);
  connect(a->quit, &QAction::triggered, this, &QWidget::close);
  connect(a->recordDrive, &QAction::triggered, this, [this] {
    RecordDialog* d = recordDialog();
    d->show();
    d->raise();
  });
  connect(a->exportLabels, &QAction::triggered, this, [this] {
    if (!m_session->isOpen()) return reportError(tr("Open a drive first: labels are exported from a drive."));
    LabelExportDialog* d = labelExportDialog();
    d->show();
    d->raise();
  });
  connect(a->importLabels, &QAction::triggered, this, [this] {
    if (!m_session->isOpen()) return reportError(tr("Open a drive first: labels are imported into a drive."));
    LabelImportDialog* d = labelImportDialog();
    d->show();
    d->raise();
  });
  connect(a->saveMask, &QAction::triggered, this, [this] { m_crayon->save(); });
  connect(a->nextFrame, &QAction::triggered, this, [this] { step(1); });
  connect(a->previousFrame, &QAction::triggered, this, [this] { step(-1); });
  connect(a->forward10, &QAction::triggered, this, [this] { step(10); });
  connect(a->back10, &QAction::triggered, this, [this] { step(-10); });
  connect(a->forward100, &QAction::triggered, this, [this] { step(100); });
  connect(a->back100, &QAction::triggered, this, [this] { step(-100); });
  connect(a->firstFrame, &QAction::triggered, this, [this] {
    if (m_session->isOpen()) showFrame(m_session->frames().firstFrame());
  });
  connect(a->lastFrame, &QAction::triggered, this, [this] {
    if (m_session->isOpen()) showFrame(m_session->frames().lastFrame());
  });
  connect(a->nextAnnotated, &QAction::triggered, this, [this] { jumpAnnotated(1); });
  connect(a->previousAnnotated, &QAction::triggered, this, [this] { jumpAnnotated(-1); });
  connect(a->showMovementPane, &QAction::triggered, this, [this] { showPane(0); });
  connect(a->showRegionsPane, &QAction::triggered, this, [this] { showPane(1); });
  connect(a->showGridsPane, &QAction::triggered, this, [this] { showPane(kGridsPane); });
  connect(a->showEvaluatePane, &QAction::triggered, this, [this] { showPane(kEvaluatePane); });
  connect(a->detectMovement, &QAction::triggered, m_session, [this] { m_session->detectMovement(); });
  connect(a->cancelJobs, &QAction::triggered, m_jobs, &JobRunner::cancelAll);
  connect(a->shortcutSheet, &QAction::triggered, this, &MainWindow::showShortcutSheet);
  connect(a->about, &QAction::triggered, this, [this] {
    QMessageBox::about(this, tr("About DigiHead Workbench"),
                       tr("<b>DigiHead Workbench</b><p>Annotates driving video with safe and unsafe regions by "
                          "demonstration: movement dots, crayon regions, Probability Grids and their evaluation, "
                          "after the DigiHead thesis.</p><p>Qt %1 · OpenCV %2</p>")
                           .arg(QString::fromLatin1(qVersion()), QStringLiteral(CV_VERSION)));
  });
  connect(a->nextDue, &QAction::triggered, this, [this] {
    if (!goToNextDue()) statusBar()->showMessage(tr("No frame due: the sampling schedule is complete."), 5000);
  });
  connect(a->carryMask, &QAction::triggered, this, [this] {
    // Without a detection there is no movement to shift by: carrying would be
    // a plain copy that looks like a carry.
    if (m_session->detectedMovement().empty())
      statusBar()->showMessage(
          tr("No detected movement to carry the mask by: detect movement (Ctrl+D) first, or copy it unshifted (P)."), 5000);
    else if (!m_crayon->carryPreviousMask([this](int from, int to) { return m_session->shiftBetween(from, to); }))
      statusBar()->showMessage(tr("No earlier region mask to carry."), 5000);
  });
  connect(a->propagateMask, &QAction::triggered, this, &MainWindow::choosePropagation);
  connect(a->startFromGrid, &QAction::triggered, this, [this] {
    if (!startMaskFromGrid()) statusBar()->showMessage(tr("No grids of this frame size yet: build them in the Grids tab."), 5000);
  });
  connect(a->classifierAssist, &QAction::toggled, this, [this](bool on) {
    m_assistant->setEnabled(on);
    if (!on) m_crayon->canvas()->setPrediction({});
    else if (m_session->isOpen() && m_tabs->currentIndex() == kRegionsPane)
      m_assistant->frameShown(m_crayon->frame(), m_crayon->canvas()->mask());
  });
  connect(a->acceptPrediction, &QAction::triggered, this, [this] {
    if (!m_crayon->canvas()->acceptPrediction(tr("Accept classifier prediction")))
      statusBar()->showMessage(tr("No classifier prediction for this frame: switch on Classifier Assist and paint."), 5000);
  });
  connect(m_assistant, &AppearanceAssistant::predictionReady, this, [this](int frame, const cv::Mat& labels) {
    if (m_session->isOpen() && frame == m_crayon->frame()) m_crayon->canvas()->setPrediction(labels);
  });
  connect(m_assistant, &AppearanceAssistant::statusChanged, this, [this](const QString& text) {
    if (!text.isEmpty()) statusBar()->showMessage(text, 8000);
  });
  connect(m_crayon->canvas(), &CrayonCanvas::maskEdited, this, [this] {
    if (m_assistant->isEnabled()) m_assistant->paintingChanged(m_crayon->frame(), m_crayon->canvas()->mask());
  });
  connect(m_grids, &GridsPane::buildFailed, this, &MainWindow::reportError);
  connect(a->annotateDrive, &QAction::triggered, this, &MainWindow::chooseAnnotator);
  connect(a->nextDoubtful, &QAction::triggered, this, [this] { goToDoubtful(1); });
  connect(a->previousDoubtful, &QAction::triggered, this, [this] { goToDoubtful(-1); });
  connect(a->acceptAutoMask, &QAction::triggered, this, [this] { acceptAutoMask(); });
  connect(a->showAutoLayer, &QAction::toggled, this, [this] { updateAutoLayer(); });
  connect(m_review, &ReviewQueue::changed, this, [this] {
    std::map<int, double> doubt;
    for (const FrameDoubt& d : m_review->queue()) doubt.emplace(d.frame, d.score);
    m_timeline->setDoubt(std::move(doubt));
    // A run may have rewritten the frame's files: read them again, not a read begun before.
    m_autoLayerFrame = m_autoLayerPending = -1;
    updateAutoLayer();
  });
  connect(a->learnFromCorrections, &QAction::toggled, m_review, &ReviewQueue::setLearnFromCorrections);
  // Learn from corrections: rebuild the grids or retrain the classifier on the hand masks (a job), whichever
  // annotated the drive, then re-annotate with it (a job).
  connect(m_review, &ReviewQueue::relearnRequested, this, [this] {
    const std::optional<Annotator> kind = m_review->lastAnnotator();
    if (!m_session->isOpen() || !kind) return m_review->relearnHandled();
    if (*kind != Annotator::Grid) {
      if (m_assistant->relearnFromDrive() == 0) return m_review->relearnHandled();
      statusBar()->showMessage(tr("Learning from the corrections: retraining the classifier…"), 5000);
    } else if (m_grids->buildFromDrive(QString::fromStdString(m_session->drive()->dir().string())) == 0) {
      m_review->relearnHandled();
    } else {
      statusBar()->showMessage(tr("Learning from the corrections: rebuilding the grids…"), 5000);
    }
  });
  connect(m_assistant, &AppearanceAssistant::relearnFinished, this, [this](bool ok, const QString& message) {
    if (!m_review->relearnPending() || m_review->lastAnnotator() == Annotator::Grid) return;
    m_review->relearnHandled();
    if (!ok) return reportError(message);
    statusBar()->showMessage(message, 5000);
    if (const std::optional<Annotator> kind = m_review->lastAnnotator()) annotateDrive(*kind);
  });
  connect(m_grids, &GridsPane::gridsChanged, this, [this] {
    if (!m_review->relearnPending() || m_review->lastAnnotator() != Annotator::Grid) return;
    m_review->relearnHandled();
    annotateDrive(Annotator::Grid);
  });
  connect(m_grids, &GridsPane::buildFailed, m_review, &ReviewQueue::relearnHandled);
  connect(m_review, &ReviewQueue::annotateFinished, this, [this](const QString& message, bool ok) {
    if (ok) statusBar()->showMessage(message, 10000);
    else reportError(message);
  });
  connect(m_evaluate, &EvaluatePane::loadFailed, this, &MainWindow::reportError);
  connect(a->resetZoom, &QAction::triggered, this, [this] {
    m_movement->previousView()->resetView();
    m_movement->currentView()->resetView();
    m_crayon->canvas()->resetView();
  });

  connect(a->deleteDot, &QAction::triggered, m_movement, &MovementPane::deleteDot);
  connect(a->acceptSuggestion, &QAction::triggered, m_movement, &MovementPane::acceptSuggestion);
  connect(a->showBands, &QAction::toggled, m_movement, &MovementPane::setShowBands);
  connect(m_movement, &MovementPane::advanceRequested, this, [this] { step(kAcceptStep); });
  connect(m_movement, &MovementPane::dotRefused, this, [this](const QString& why) { statusBar()->showMessage(why, 5000); });
  connect(m_movement, &MovementPane::showSuggestionChanged, this, [this] { requestSuggestion(); });

  CrayonCanvas* canvas = m_crayon->canvas();
  connect(a->toolSafe, &QAction::triggered, this, [canvas] { canvas->setLabel(kSafe); });
  connect(a->toolUnsafe, &QAction::triggered, this, [canvas] { canvas->setLabel(kUnsafe); });
  connect(a->toolEraser, &QAction::triggered, this, [canvas] { canvas->setLabel(kUnannotated); });
  connect(a->fillClosedStrokes, &QAction::toggled, canvas, &CrayonCanvas::setFillClosedStrokes);
  connect(a->hideOverlay, &QAction::toggled, this, [canvas](bool hide) { canvas->setOverlayVisible(!hide); });
  connect(a->brushSmaller, &QAction::triggered, this,
          [canvas] { canvas->setBrushSize(canvas->brushSize() - std::max(1, canvas->brushSize() / 8)); });
  connect(a->brushLarger, &QAction::triggered, this,
          [canvas] { canvas->setBrushSize(canvas->brushSize() + std::max(1, canvas->brushSize() / 8)); });
  connect(a->copyPreviousMask, &QAction::triggered, this, [this] {
    if (m_crayon->previousMaskFrame() < 0) statusBar()->showMessage(tr("No earlier region mask to copy."), 5000);
    else m_crayon->copyPreviousMask();
  });
  connect(m_crayon, &CrayonPane::masksChanged, m_session, &DriveSession::masksChanged);
  connect(m_crayon, &CrayonPane::saveFailed, this, &MainWindow::reportError);
  connect(m_crayon, &CrayonPane::brushSizeChanged, m_settings, &WorkbenchSettings::setBrushSize);
  connect(m_crayon, &CrayonPane::overlayOpacityChanged, m_settings, &WorkbenchSettings::setOverlayOpacity);

  connect(m_session, &DriveSession::driveOpened, this, &MainWindow::showOpenedDrive);
  connect(m_session, &DriveSession::detectionChanged, this, &MainWindow::showDetection);
  connect(m_session, &DriveSession::detectionMethodChanged, this, [this] {
    m_suggester->setDrive(*m_session->drive(), m_session->frames(), detectorOfVisualMethod(m_session->detectionMethod()));
    m_vectorFrame.reset();
  });
  connect(m_session, &DriveSession::annotationsChanged, this, [this] {
    updateMarkers();
    updateStatus();
    updateGuidance();
  });
  connect(m_session, &DriveSession::message, statusBar(), &QStatusBar::showMessage);
  connect(m_session, &DriveSession::failed, this, &MainWindow::reportError);
  connect(m_session, &DriveSession::saveFailed, this, &MainWindow::reportError);

  connect(m_tabs, &QTabWidget::currentChanged, this, &MainWindow::showPane);
  connect(m_timeline, &TimelineWidget::frameRequested, this, &MainWindow::showFrame);
  connect(m_accel, &AccelPane::frameRequested, this, &MainWindow::showFrame);
  connect(m_settings, &WorkbenchSettings::changed, this, [this](const QString& key) {
    if (key == WorkbenchSettings::kRecentDrives) rebuildRecentMenu();
    if (key.startsWith("movement/")) applySettings();
  });
}

void MainWindow::applySettings() {
  m_session->setClassifier(MovementClassifier(m_settings->classBands()));
  m_movement->setClassifier(m_session->classifier());
  m_crayon->setBrushSize(m_settings->brushSize());
  m_crayon->setOverlayOpacity(m_settings->overlayOpacity());
  updateStatus();
}

void MainWindow::showPane(int index) {
  if (m_tabs->currentIndex() != index) m_tabs->setCurrentIndex(index);
  const bool movement = index == kMovementPane;
  const bool regions = index == kRegionsPane;
  for (QAction* x : m_actions->movementActions()) x->setEnabled(movement);
  for (QAction* x : m_actions->crayonActions()) x->setEnabled(regions);
  m_undoGroup->setActiveStack(regions ? m_crayon->undoStack() : m_movement->undoStack());
  updateSidePanes();
  updateGuidance();
  requestSuggestion();
  if (regions && m_session->isOpen() && m_assistant->isEnabled()) m_assistant->frameShown(m_crayon->frame(), m_crayon->canvas()->mask());
}

void MainWindow::showShortcutSheet() {
  if (!m_shortcutSheet) m_shortcutSheet = new ShortcutSheet(this);
  // Generated from the window's actions, so the sheet lists exactly the keys
  // that work, including any changed since the last time it was shown.
  m_shortcutSheet->fill(findChildren<QAction*>(), m_actions->movementActions(), m_actions->crayonActions());
  m_shortcutSheet->show();
  m_shortcutSheet->raise();
  m_shortcutSheet->activateWindow();
}

void MainWindow::rebuildRecentMenu() {
  m_recentMenu->clear();
  const QStringList recent = m_settings->recentDrives();
  int i = 0;
  for (const QString& dir : recent) {
    QAction* x = m_recentMenu->addAction(QStringLiteral("&%1 %2").arg(i + 1).arg(dir));
    x->setObjectName(QStringLiteral("actionRecentDrive%1").arg(i++));
    x->setData(dir);
    connect(x, &QAction::triggered, this, [this, dir] { openDrive(dir); });
  }
  m_recentMenu->setEnabled(!recent.isEmpty());
}

void MainWindow::chooseDrive() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Open Drive"));
  if (!dir.isEmpty()) openDrive(dir);
}

bool MainWindow::openDrive(const QString& dir, bool quiet) {
  std::optional<PendingDrive> pending = readDrive(dir, quiet);
  if (!pending || !lockDrive(*pending, quiet) || !resolveUnsavedBeforeOpening(quiet)) return false;
  endDriveJobs();
  setAnnotationStores(*pending);
  m_lastError.clear();
  m_settings->addRecentDrive(dir);
  m_session->adopt(std::move(*pending));  // the panes follow through driveOpened()
  offerRecovery(quiet);
  return true;
}

std::optional<PendingDrive> MainWindow::readDrive(const QString& dir, bool quiet) {
  try {
    return m_session->load(dir);
  } catch (const std::exception& e) {
    m_lastError = QString::fromLocal8Bit(e.what());
    statusBar()->showMessage(tr("Cannot open drive: %1").arg(m_lastError), 10000);
    if (!quiet) QMessageBox::critical(this, tr("Cannot open drive"), m_lastError);
    return std::nullopt;
  }
}

bool MainWindow::lockDrive(PendingDrive& pending, bool quiet) {
  // Another live workbench holding the lock is asked about (quiet: refused).
  try {
    if (const std::optional<QString> holder = m_session->lock(pending, false)) {
      m_lastError = tr("The drive is open in another workbench: %1.").arg(*holder);
      if (quiet || QMessageBox::question(this, tr("Drive in use"),
                                         tr("%1\nOpen it anyway? Two workbenches saving the same annotations "
                                            "overwrite each other's work.")
                                             .arg(m_lastError)) != QMessageBox::Yes) {
        statusBar()->showMessage(m_lastError, 10000);
        return false;
      }
      m_session->lock(pending, true);
    }
  } catch (const std::exception& e) {  // a read-only folder: open it unlocked
    statusBar()->showMessage(tr("Opened without a lock: %1").arg(QString::fromLocal8Bit(e.what())), 10000);
  }
  return true;
}

void MainWindow::endDriveJobs() {
  // Each stops at the next frame or file, written whole: the wait is short.
  m_review->endRun();
  m_jobs->cancelLane(m_autoLane);
  m_autoLayerPending = m_autoLayerFrame = -1;
  if (m_propagateJob) m_jobs->cancelAndWait(m_propagateJob);
  while (!m_importJobs.empty()) {
    const auto [key, id] = *m_importJobs.begin();
    m_jobs->cancelAndWait(id);
    m_importJobs.erase(key);
  }
}

bool MainWindow::resolveUnsavedBeforeOpening(bool quiet) {
  // Unsaved painting is asked about as on closing (Save / Discard / Cancel),
  // once the new drive is known to open. Quiet with no prompt set (the
  // command line, grabs): saved without asking.
  if (!quiet || m_unsavedPrompt) return resolveUnsaved();
  m_crayon->saveIfModified();
  return true;
}

void MainWindow::setAnnotationStores(const PendingDrive& pending) {
  const Drive& drive = pending.drive;
  const cv::Size size = pending.frames->source().frameSize();
  const QSize qsize(size.width, size.height);
  const AnnotationStore store(drive.annotationsDir());
  m_crayon->setStore(store, AnnotationStore(drive.annotationsDir() / "recovery"), qsize);
  resetCrayonModes();
}

void MainWindow::showOpenedDrive() {
  const Drive& drive = *m_session->drive();
  const FrameSource& src = m_session->frames();
  m_loader->setSource(src);
  m_suggester->setDrive(drive, src, detectorOfVisualMethod(m_session->detectionMethod()));
  m_vectorFrame.reset();
  m_assistant->setDrive(drive, [this](int f) {
    const int width = m_session->isOpen() ? m_session->frames().frameSize().width : 640;
    return m_session->classifier().classify(m_session->shiftOf(f).value_or(0.0), width);
  });
  m_review->setDrive(drive);
  m_session->loadKeptDetection();
  m_movement->clearSuggestions();
  m_timeline->setDetectedClasses({}, m_session->classifier().bandsPerSide());
  const QString dir = QString::fromStdString(drive.dir().string());
  m_grids->setDrive(dir);
  for (const QString& d : m_settings->recentDrives()) m_evaluate->addDriveChoice(d);
  m_evaluate->setTrainDrive(dir);
  m_evaluate->setTestDrive(dir);
  setWindowTitle(tr("DigiHead Workbench — %1").arg(QString::fromStdString(drive.name())));
  m_timeline->setRange(src.firstFrame(), src.lastFrame());
  m_accel->clear(tr("Loading the accelerometer (accel.csv)…"));
  loadAccelerometer();
  m_frame = m_shownFrame = src.firstFrame() - 1;  // force a full refresh
  showFrame(src.firstFrame());
  updateMarkers();
  updateGuidance();
}

void MainWindow::offerRecovery(bool quiet) {
  const std::vector<int> recoverable = m_crayon->recoverableFrames();
  if (recoverable.empty() || quiet) return;
  const int f = recoverable.front();
  // Name every frame: "No" discards them all.
  QStringList frames;
  for (int r : recoverable) frames << QString::number(r);
  const QString question =
      recoverable.size() == 1
          ? tr("Region painting on frame %1 was not saved when the workbench last closed. Restore it?").arg(f)
          : tr("Region painting on frames %1 was not saved when the workbench last closed. Restore frame %2? "
               "No discards all of them.")
                .arg(frames.join(", "))
                .arg(f);
  if (QMessageBox::question(this, tr("Recover unsaved work"), question) == QMessageBox::Yes) {
    showPane(1);
    showFrame(f);
    waitForFrame();  // the pane must be on frame f before the recovery copy is loaded
    m_crayon->restoreRecovery();
  } else {
    m_crayon->discardRecovery();
  }
}

void MainWindow::resetCrayonModes() {
  // A mode left on from the last drive would surprise the first stroke on this
  // one (erasing instead of painting, a hidden overlay, a classifier trained on
  // another drive). Brush size and opacity are preferences and stay (settings).
  // setChecked, not trigger(): the crayon actions are disabled off the Regions tab.
  m_actions->toolSafe->setChecked(true);
  m_crayon->canvas()->setLabel(kSafe);
  m_actions->fillClosedStrokes->setChecked(false);
  m_actions->hideOverlay->setChecked(false);
  m_actions->classifierAssist->setChecked(false);
}

void MainWindow::loadAccelerometer() {
  const int generation = ++m_accelJob;
  const std::filesystem::path path = m_session->drive()->accelPath();
  if (!std::filesystem::exists(path)) {
    m_accel->setStream(AccelStream{});  // says the drive has none
    return;
  }
  // accel.csv can hold hundreds of thousands of rows: parse it off the GUI thread.
  auto stream = std::make_shared<AccelStream>();
  m_jobs->start(
      tr("Loading accelerometer"),
      [path, stream](const JobControl&) {
        *stream = AccelStream::read(path);
        return QVariant(static_cast<qulonglong>(stream->samples().size()));
      },
      [this, generation, stream](const JobResult& r) {
        if (generation != m_accelJob) return;  // another drive was opened meanwhile
        if (r.outcome == JobResult::Outcome::Finished) m_accel->setStream(*stream);
        else m_accel->clear(r.outcome == JobResult::Outcome::Failed ? tr("accel.csv cannot be read.") : tr("Not loaded."));
        if (r.outcome == JobResult::Outcome::Failed) reportError(r.error);
      });
}

void MainWindow::showFrame(int frame) {
  if (!m_session->isOpen()) return;
  const FrameSource& src = m_session->frames();
  frame = std::clamp(frame, src.firstFrame(), src.lastFrame());
  if (frame == m_frame) return;
  m_frame = frame;
  m_timeline->setCurrent(frame);
  m_accel->setCurrent(frame);
  updateStatus();
  refreshFrames();
}

void MainWindow::refreshFrames() {
  const FrameSource& src = m_session->frames();
  const int frame = m_frame;
  const int lag = m_session->drive()->movementLag();
  const int before = frame - lag;
  // A frame is ready when it is decoded, absent from the drive, or failed to decode (shown blank).
  auto ready = [&](int f) { return f < src.firstFrame() || !src.has(f) || m_loader->isCached(f) || !m_loader->error(f).isEmpty(); };
  // Next frames first (the usual direction), then the other ways a key can go.
  const std::vector<int> guesses = {frame + 1, frame + 1 - lag, frame + 2, frame + 2 - lag, frame - 1, frame - 1 - lag,
                                    frame + 10, frame + 10 - lag, frame - 10, frame - 10 - lag};
  if (!ready(frame) || !ready(before)) {
    // Keep showing the previous frame; the loader calls back when these arrive.
    m_loader->request({frame, before}, guesses);
    // Beside the decode; whether the frame has a hand mask is known once it shows.
    if (m_autoLayerFrame != frame && m_actions->showAutoLayer->isChecked() && m_review->hasAuto(frame)) requestAutoLayer(frame);
    return;
  }
  const QImage current = m_loader->cached(frame);
  const QImage previous = before >= src.firstFrame() ? m_loader->cached(before) : QImage();
  m_shownFrame = frame;
  m_movement->setFrames(frame, previous, current, before >= src.firstFrame() ? m_loader->error(before) : QString(),
                        m_loader->error(frame));
  m_crayon->setFrame(frame, current);
  updateAutoLayer();
  m_shownImage = current;
  updateSidePanes();
  requestSuggestion();
  if (m_tabs->currentIndex() == kRegionsPane && m_assistant->isEnabled()) m_assistant->frameShown(frame, m_crayon->canvas()->mask());
  m_loader->request({}, guesses);
  emit frameShown(frame);
}

void MainWindow::updateSidePanes() {
  if (!m_session->isOpen()) return;
  // Only the visible one: recolouring a grid costs a few milliseconds.
  if (m_tabs->currentIndex() == kGridsPane) m_grids->setCurrentFrame(m_shownFrame, m_shownImage, m_session->shiftOf(m_shownFrame));
  if (m_tabs->currentIndex() == kEvaluatePane) m_evaluate->setPreviewFrame(m_shownFrame, m_shownImage, m_session->shiftOf(m_shownFrame));
}

void MainWindow::showDetection() {
  m_movement->clearSuggestions();
  m_vectorFrame.reset();
  const MovementClassifier& classifier = m_session->classifier();
  const int width = m_session->isOpen() ? m_session->frames().frameSize().width : 640;
  std::map<int, MovementClass> classes;
  std::map<int, double> confidence;
  for (const auto& [f, e] : m_session->detectedMovement()) {
    if (!e.valid()) continue;
    classes[f] = classifier.classify(e.shiftX, width);
    m_movement->setSuggestion(f, MovementSuggestion{e, {}});
    confidence.emplace(f, e.confidence);
  }
  m_timeline->setDetectedClasses(std::move(classes), classifier.bandsPerSide());
  m_review->setMovementConfidence(std::move(confidence));
  updateGuidance();
  updateStatus();
  updateSidePanes();
  requestSuggestion();
}

void MainWindow::requestSuggestion() {
  // Only the movement pane draws vectors; painting regions costs no detection.
  if (!m_session->isOpen() || m_tabs->currentIndex() != kMovementPane || !m_movement->showSuggestion()) return;
  if (m_vectorFrame == m_shownFrame) return;
  m_suggester->request(m_shownFrame);
}

void MainWindow::applySuggestion(int frame, const MovementSuggestion& s) {
  if (!m_session->isOpen()) return;
  const std::map<int, MovementEstimate>& detected = m_session->detectedMovement();
  // Vectors are kept for one frame only (a few hundred per frame add up over a
  // drive); the others keep their estimate, which is all accepting needs.
  if (m_vectorFrame && *m_vectorFrame != frame) {
    const auto it = detected.find(*m_vectorFrame);
    if (it != detected.end() && it->second.valid())
      m_movement->setSuggestion(*m_vectorFrame, MovementSuggestion{it->second, {}});
    else
      m_movement->clearSuggestion(*m_vectorFrame);
  }
  m_vectorFrame = frame;
  // A drive-wide detection's estimate stays the suggestion (the same value when
  // the same detector made it); this adds the vectors behind it.
  MovementSuggestion shown = s;
  if (const auto it = detected.find(frame); it != detected.end()) shown.estimate = it->second;
  if (shown.estimate.valid()) m_movement->setSuggestion(frame, shown);
}

bool MainWindow::goToNextDue() {
  const std::optional<int> f = AnnotationSchedule::next(m_session->framesDue(m_tabs->currentIndex() == kRegionsPane), m_frame);
  if (!f) return false;
  showFrame(*f);
  return true;
}

QString MainWindow::guidanceText() const { return m_dueLabel->text(); }

void MainWindow::updateGuidance() {
  if (!m_session->isOpen()) {
    m_dueLabel->clear();
    return;
  }
  const std::size_t dots = m_session->framesDue(false).size(), regions = m_session->framesDue(true).size();
  m_dueLabel->setText(tr("Due: %1, %2%3")
                          .arg(counted(static_cast<long long>(dots), tr("%1 dot"), tr("%1 dots")),
                               counted(static_cast<long long>(regions), tr("%1 region"), tr("%1 regions")))
                          .arg(m_session->detectedMovement().empty() ? tr(" (detect movement for the turns)") : QString()));
}

bool MainWindow::startMaskFromGrid() {
  const std::optional<PGridSet>& set = m_grids->grids();
  if (!m_session->isOpen() || !set || set->empty() || set->size() != m_session->frames().frameSize()) return false;
  const cv::Size size = set->size();
  const MovementClass c = set->classifier().classify(m_session->shiftOf(m_crayon->frame()).value_or(0.0), size.width);
  const CellLayout layout{size, m_grids->cellSize()};
  const cv::Mat labels =
      expandCells(classifyCells(set->effectiveCells(c, layout.cell), layout, ThresholdRule(0.9), GridWeights{}), layout);
  return m_crayon->startFrom(labels, tr("Start from the %1 grid").arg(QString::fromStdString(set->classifier().name(c))));
}

bool MainWindow::waitForFrame(int timeoutMs) {
  QElapsedTimer clock;
  clock.start();
  if (framePending()) {
    QEventLoop loop;
    QTimer timer;
    timer.setSingleShot(true);
    connect(&timer, &QTimer::timeout, &loop, &QEventLoop::quit);
    connect(this, &MainWindow::frameShown, &loop, [this, &loop] {
      if (!framePending()) loop.quit();
    });
    timer.start(timeoutMs);
    loop.exec();
  }
  // The frame's auto layer arrives from its lane just after.
  while (!m_jobs->laneIdle(m_autoLane) && clock.elapsed() < timeoutMs) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    QThread::msleep(1);
  }
  return !framePending();
}

void MainWindow::step(int frames) { showFrame(m_frame + frames); }

void MainWindow::jumpAnnotated(int direction) {
  if (!m_session->isOpen()) return;
  std::vector<int> frames;
  if (m_tabs->currentIndex() == 0) {
    for (const auto& [f, dot] : m_session->movementDots().dots()) frames.push_back(f);
  } else {
    frames = m_session->annotations().maskFrames();
  }
  if (direction > 0) {
    auto it = std::upper_bound(frames.begin(), frames.end(), m_frame);
    if (it != frames.end()) showFrame(*it);
  } else {
    auto it = std::lower_bound(frames.begin(), frames.end(), m_frame);
    if (it != frames.begin()) showFrame(*std::prev(it));
  }
}

void MainWindow::updateMarkers() {
  if (!m_session->isOpen()) return;
  std::set<int> dots;
  for (const auto& [f, d] : m_session->movementDots().dots()) dots.insert(f);
  m_timeline->setMovementMarks(std::move(dots));
  std::vector<int> masks = m_session->annotations().maskFrames();
  m_timeline->setRegionMarks(std::set<int>(masks.begin(), masks.end()));
  m_review->setHandFrames(std::move(masks));
}

bool MainWindow::wantsAutoLayer(int frame) const {
  // A hand mask always wins: where one is saved, the auto layer is not shown.
  // The crayon pane looked for it when the frame was shown (no second look at the disk).
  if (!m_session->isOpen() || !m_actions->showAutoLayer->isChecked() || !m_review->hasAuto(frame)) return false;
  return frame == m_crayon->frame() ? !m_crayon->hasSavedMask()
                                    : !std::filesystem::exists(m_session->annotations().maskPath(frame));
}

void MainWindow::updateAutoLayer() {
  CrayonCanvas* canvas = m_crayon->canvas();
  const int frame = m_crayon->frame();
  if (!wantsAutoLayer(frame)) {
    canvas->setAutoLayerImage({});
    return;
  }
  if (m_autoLayerFrame == frame) {
    canvas->setAutoLayerImage(m_autoLayer);
    return;
  }
  // Until it is read the canvas shows none (setFrame() cleared another
  // frame's), or this frame's from before a run rewrote it.
  requestAutoLayer(frame);
}

void MainWindow::requestAutoLayer(int frame) {
  if (m_autoLayerPending == frame) return;
  const auto files = m_review->autoFiles(frame);
  if (!files) return;
  m_autoLayerPending = frame;
  m_jobs->startLatest(
      m_autoLane,
      [files = *files](const JobControl&) {
        return QVariant::fromValue(autoLayerImage(cv::imread(files.first.string(), cv::IMREAD_GRAYSCALE),
                                                  cv::imread(files.second.string(), cv::IMREAD_GRAYSCALE)));
      },
      [this, frame](const JobResult& r) {
        m_autoLayerPending = -1;
        if (r.outcome != JobResult::Outcome::Finished) return;
        m_autoLayer = r.value.value<QImage>();
        m_autoLayerFrame = frame;
        if (m_crayon->frame() == frame && m_shownFrame == frame) updateAutoLayer();
      });
}

std::vector<Annotator> MainWindow::availableAnnotators() const {
  std::vector<Annotator> out;
  const std::optional<PGridSet>& set = m_grids->grids();
  if (m_session->isOpen() && set && !set->empty() && set->size() == m_session->frames().frameSize()) out.push_back(Annotator::Grid);
  if (const AppearanceModel* model = m_assistant->model()) {
    out.push_back(Annotator::Classifier);
    if (model->hasPrior()) out.push_back(Annotator::Combined);
  }
  return out;
}

void MainWindow::chooseAnnotator() {
  if (!m_session->isOpen()) return;
  const std::vector<Annotator> kinds = availableAnnotators();
  if (kinds.empty()) {
    statusBar()->showMessage(tr("Nothing to annotate with yet: build grids in the Grids tab, or paint with Classifier "
                                "Assist (I) on the Regions tab."),
                             8000);
    return;
  }
  Annotator kind = kinds.front();
  if (kinds.size() > 1) {
    QStringList names;
    for (Annotator k : kinds) names << QString::fromStdString(annotatorName(k));
    bool ok = false;
    const QString name = QInputDialog::getItem(this, tr("Annotate Drive"),
                                               tr("Annotate every frame into auto/ with (hand masks are kept):"), names,
                                               0, false, &ok);
    if (!ok) return;
    kind = annotatorFromName(name.toStdString());
  }
  annotateDrive(kind);
}

int MainWindow::annotateDrive(Annotator kind) {
  if (!m_session->isOpen()) return 0;
  const std::vector<Annotator> kinds = availableAnnotators();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    statusBar()->showMessage(kind == Annotator::Grid
                                 ? tr("No grids of this frame size yet: build them in the Grids tab.")
                                 : tr("No classifier model yet: paint with Classifier Assist (I) on the Regions tab."),
                             8000);
    return 0;
  }
  if (m_review->running()) {
    statusBar()->showMessage(tr("Annotate Drive is already running."), 5000);
    return 0;
  }
  std::shared_ptr<const FrameAnnotator> annotator;
  try {
    if (kind == Annotator::Grid) {
      GridAnnotatorOptions o;
      o.cell = m_grids->cellSize();
      annotator = makeGridAnnotator(*m_grids->grids(), o);
    } else {
      annotator = makeAppearanceAnnotator(*m_assistant->model(), kind, m_assistant->threshold());
    }
  } catch (const std::exception& e) {
    reportError(QString::fromLocal8Bit(e.what()));
    return 0;
  }
  // The classes as shiftOf() gives them: a hand dot, else the detection.
  return m_review->annotate(std::move(annotator), m_session->frameShifts());
}

bool MainWindow::acceptAutoMask() {
  if (!m_session->isOpen()) return false;
  const int frame = m_crayon->frame();
  if (std::filesystem::exists(m_session->annotations().maskPath(frame))) {
    statusBar()->showMessage(tr("Frame %1 already has a hand mask; it is kept.").arg(frame), 5000);
    return false;
  }
  const cv::Mat mask = m_review->autoMask(frame);
  if (mask.empty()) {
    statusBar()->showMessage(tr("No auto mask for frame %1: annotate the drive first (Ctrl+Shift+A).").arg(frame), 5000);
    return false;
  }
  return m_crayon->startFrom(mask, tr("Accept auto mask")) && m_crayon->save();
}

QString MainWindow::propagationBlocker() const {
  if (!m_session->isOpen()) return tr("Open a drive first.");
  if (m_propagateJob) return tr("Propagate is already running.");
  const cv::Mat& mask = m_crayon->canvas()->mask();
  if (mask.empty() || cv::countNonZero(mask) == 0)
    return tr("No mask on frame %1 to propagate: paint it first (or copy or carry an earlier one, P / C).")
        .arg(m_crayon->frame());
  // As for Carry: without a detection every frame would get a plain copy that looks like a carry.
  if (m_session->detectedMovement().empty())
    return tr("No detected movement to propagate the mask by: detect movement (Ctrl+D) first.");
  return {};
}

void MainWindow::choosePropagation() {
  // Say why before asking N, as C and G do.
  if (const QString why = propagationBlocker(); !why.isEmpty()) {
    statusBar()->showMessage(why, 5000);
    return;
  }
  bool ok = false;
  const int count = QInputDialog::getInt(this, tr("Propagate"),
                                         tr("Carry frame %1's mask over the next N frames (a frame with a mask stops it):")
                                             .arg(m_crayon->frame()),
                                         m_propagateCount, 1, 10000, 1, &ok);
  if (!ok) return;
  m_propagateCount = count;
  propagateMask(count);
}

int MainWindow::propagateMask(int count) {
  if (count < 1) return 0;
  if (const QString why = propagationBlocker(); !why.isEmpty()) {
    statusBar()->showMessage(why, 5000);
    return 0;
  }
  // The source becomes a hand mask first: the carried frames must not
  // outlive the painting they came from (saveFailed() reports an error).
  if (!m_crayon->saveIfModified()) return 0;
  const std::filesystem::path dir = m_session->drive()->dir();
  m_propagateJob = startMaskPropagation(
      *m_jobs, *m_session, m_crayon->canvas()->mask(), m_crayon->frame(), count, [this, dir](const PropagationRun& run) {
        m_propagateJob = 0;
        if (!m_session->isOpen() || m_session->drive()->dir() != dir) return;  // another drive meanwhile
        m_session->masksChanged();  // timeline marks, review queue, guidance
        refreshFrames();            // a propagated frame on screen is reloaded from disk
        if (run.result.outcome == JobResult::Outcome::Failed) reportError(propagationMessage(run));
        else statusBar()->showMessage(propagationMessage(run), 10000);
      });
  return m_propagateJob;
}

bool MainWindow::goToDoubtful(int direction) {
  if (!m_session->isOpen()) return false;
  const int frame = m_review->step(m_frame, direction);
  if (frame < 0) {
    statusBar()->showMessage(m_review->queue().empty()
                                 ? tr("The review queue is empty: annotate the drive first (Ctrl+Shift+A).")
                                 : tr("No more doubtful frames that way."),
                             5000);
    return false;
  }
  if (m_tabs->currentIndex() != kRegionsPane) showPane(kRegionsPane);
  showFrame(frame);
  if (const std::optional<FrameDoubt> d = m_review->doubtOf(frame))
    statusBar()->showMessage(tr("Doubt %1 — %2 % of pixels unsure, movement doubt %3, %4 from a hand mask")
                                 .arg(d->score, 0, 'f', 2)
                                 .arg(100 * d->region, 0, 'f', 0)
                                 .arg(d->movement, 0, 'f', 2)
                                 .arg(d->distance >= 1 ? tr("far") : tr("%1 frames").arg(std::lround(d->distance * m_review->options().farFrames))),
                             10000);
  return true;
}

void MainWindow::updateStatus() {
  if (!m_session->isOpen()) {
    m_frameLabel->setText(tr("No drive open — File ▸ Open Drive, or drop a drive folder here"));
    m_classLabel->clear();
    return;
  }
  const FrameSource& src = m_session->frames();
  QString text = tr("Frame %1 / %2").arg(m_frame).arg(src.lastFrame());
  if (!src.has(m_frame)) text += tr(" — missing from the drive");
  m_frameLabel->setText(text);
  const MovementDot* d = m_session->movementDots().find(m_frame);
  if (d) {
    const cv::Size size = src.frameSize();
    const double shift = d->x - imageCentre(size).x;
    const MovementClassifier& classifier = m_session->classifier();
    m_classLabel->setText(tr("Class %1 (dot)").arg(QString::fromStdString(classifier.name(classifier.classify(shift, size.width)))));
  } else {
    m_classLabel->setText(tr("Class —"));
  }
}

RecordDialog* MainWindow::recordDialog() {
  if (!m_record) {
    m_record = new RecordDialog(m_jobs, this);
    connect(m_record, &RecordDialog::recorded, this, [this](const QString& dir) { openDrive(dir); });
  }
  return m_record;
}

LabelExportDialog* MainWindow::labelExportDialog() {
  if (!m_labelExport) {
    m_labelExport = new LabelExportDialog(this);
    connect(m_labelExport, &QDialog::accepted, this, [this] {
      try {
        startLabelExport(m_labelExport->params());
      } catch (const std::exception& e) {
        reportError(QString::fromStdString(e.what()));
      }
    });
  }
  if (m_session->isOpen()) m_labelExport->setDrive(QString::fromStdString(m_session->drive()->dir().string()));
  return m_labelExport;
}

LabelImportDialog* MainWindow::labelImportDialog() {
  if (!m_labelImport) {
    m_labelImport = new LabelImportDialog(this);
    connect(m_labelImport, &QDialog::accepted, this, [this] {
      try {
        startLabelImport(m_labelImport->params());
      } catch (const std::exception& e) {
        reportError(QString::fromStdString(e.what()));
      }
    });
  }
  if (m_session->isOpen()) m_labelImport->setDrive(QString::fromStdString(m_session->drive()->dir().string()));
  return m_labelImport;
}

int MainWindow::startLabelExport(const LabelExportParams& params) {
  LabelExportParams p = params;
  p.workers = m_jobs->maxWorkers();  // the GUI thread keeps a core of its own
  const QString out = QString::fromStdString(p.out.string());
  return m_jobs->start(
      tr("Exporting labels"),
      [p](const JobControl& job) { return QVariant(static_cast<qulonglong>(exportLabels(p, job).frames)); },
      [this, out](const JobResult& r) {
        if (r.outcome == JobResult::Outcome::Finished)
          statusBar()->showMessage(tr("Exported %1 into %2").arg(counted(r.value.toLongLong(), tr("%1 mask"), tr("%1 masks")), out), 10000);
        else if (r.outcome == JobResult::Outcome::Failed) reportError(r.error);
      });
}

int MainWindow::startLabelImport(const LabelImportParams& params) {
  if (!m_session->isOpen()) return 0;
  m_crayon->saveIfModified();  // the import may replace the current frame's mask (with overwrite)
  LabelImportParams p = params;
  p.drive = m_session->drive()->dir();
  p.out.clear();
  p.lockDrive = false;  // this workbench holds the drive's lock
  p.workers = m_jobs->maxWorkers();
  const int id = m_jobs->start(
      tr("Importing labels"),
      [p](const JobControl& job) { return QVariant(static_cast<qulonglong>(importLabels(p, job).masks)); },
      [this, next = m_nextImport](const JobResult& r) {
        m_importJobs.erase(next);
        if (r.outcome == JobResult::Outcome::Finished) {
          updateMarkers();
          refreshFrames();  // the current mask was saved before: this reloads it from disk
          statusBar()->showMessage(counted(r.value.toLongLong(), tr("Imported %1 mask"), tr("Imported %1 masks")), 10000);
        } else if (r.outcome == JobResult::Outcome::Failed) {
          reportError(r.error);
        }
      });
  m_importJobs.emplace(m_nextImport++, id);
  return id;
}

QString MainWindow::statusText() const { return m_frameLabel->text(); }

FrameView* MainWindow::frameView() const { return m_movement->currentView(); }

void MainWindow::reportError(const QString& message) {
  m_lastError = message;
  statusBar()->showMessage(message, 15000);
}

bool MainWindow::resolveUnsaved() {
  if (!m_crayon->hasUnsavedChanges()) return true;
  const QString q = tr("The region mask of frame %1 has unsaved changes. Save them?").arg(m_crayon->frame());
  const QMessageBox::StandardButton answer =
      m_unsavedPrompt ? m_unsavedPrompt(q)
                      : QMessageBox::question(this, tr("Unsaved changes"), q,
                                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel,
                                              QMessageBox::Save);
  if (answer == QMessageBox::Save) return m_crayon->save();
  if (answer == QMessageBox::Discard) {
    m_crayon->discardChanges();
    return true;
  }
  return false;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!resolveUnsaved()) {
    e->ignore();
    return;
  }
  endDriveJobs();  // before the lock goes
  m_jobs->cancelAll();
  m_session->releaseLock();
  m_settings->setWindowGeometry(saveGeometry());
  m_settings->setWindowState(saveState());
  m_settings->sync();
  e->accept();
}

QString MainWindow::driveDirOf(const QMimeData* mime) {
  if (!mime || !mime->hasUrls()) return {};
  for (const QUrl& url : mime->urls()) {
    if (!url.isLocalFile()) continue;
    const QFileInfo info(url.toLocalFile());
    if (info.isDir()) return info.absoluteFilePath();
    if (info.fileName() == "drive.json") return info.absolutePath();
  }
  return {};
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  if (!driveDirOf(e->mimeData()).isEmpty()) e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
  const QString dir = driveDirOf(e->mimeData());
  if (dir.isEmpty()) return;
  e->acceptProposedAction();
  openDrive(dir);
}

QStringList MainWindow::grabPanes(const QString& dir) {
  QDir().mkpath(dir);
  QStringList written;
  // Screenshots go into the documentation: at most 960 px wide and palette
  // colours (8-bit), which keeps a pane to a few hundred kB.
  auto save = [&](QWidget* w, const QString& name) {
    const QString path = QDir(dir).filePath(name);
    QImage img = w->grab().toImage();
    if (img.width() > kGrabWidth) img = img.scaledToWidth(kGrabWidth, Qt::SmoothTransformation);
    img = img.convertToFormat(QImage::Format_Indexed8, Qt::DiffuseDither | Qt::PreferDither);
    if (img.save(path, "PNG", 0)) written << path;
  };
  waitForFrame();
  const int tab = m_tabs->currentIndex();
  showPane(0);
  // The shown frame's point vectors are detected in the background.
  for (int i = 0; i < 400 && (!m_suggester->idle() || m_vectorFrame != m_shownFrame); ++i) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
    QThread::msleep(5);
  }
  save(m_movement, "movement.png");
  showPane(1);
  save(m_crayon, "regions.png");
  save(m_accel, "accelerometer.png");
  save(m_timeline, "timeline.png");
  showPane(kGridsPane);
  for (int i = 0; i < 400 && m_grids->thumbnailsPending(); ++i) {  // rendered off the GUI thread
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
    QThread::msleep(5);
  }
  save(m_grids, "grids.png");
  showPane(kEvaluatePane);
  save(m_evaluate, "evaluate.png");
  showPane(tab);
  save(this, "window.png");
  return written;
}

}  // namespace digihead
