#include "main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QCoreApplication>
#include <QDir>
#include <QDialog>
#include <QDockWidget>
#include <QHeaderView>
#include <QInputDialog>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QEventLoop>
#include <QTimer>
#include <QFileDialog>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <QLabel>
#include <QMenuBar>
#include <QMimeData>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QThread>
#include <QToolBar>
#include <QUndoGroup>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <filesystem>
#include <opencv2/core/version.hpp>

#include "accel_pane.h"
#include "appearance_assistant.h"
#include "common/image_geometry.h"
#include "crayon_canvas.h"
#include "crayon_pane.h"
#include "evaluate_pane.h"
#include "grids_pane.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/detection_file.h"
#include "movement/drive_movement_detection.h"
#include "frame_loader.h"
#include "frame_view.h"
#include "image_convert.h"
#include "job_runner.h"
#include "job_status_widget.h"
#include "movement_pane.h"
#include "record_dialog.h"
#include "label_interop_dialog.h"
#include "review_queue.h"
#include "suggestion_loader.h"
#include "timeline_widget.h"
#include "workbench_actions.h"
#include "workbench_settings.h"

namespace digihead {

namespace {
constexpr std::size_t kCacheFrames = 64;  // ~60 MB of 640×480 colour frames
/// Accepting a suggestion moves on by the thesis's sampling step while turning.
constexpr int kAcceptStep = 10;
constexpr int kGrabWidth = 960;

/// Where a drive-wide detection is kept between sessions: the drive's cache/
/// (outside annotations/ and truth/), in `digihead-cli detect --out`'s format,
/// beside a key saying what it was detected from.
std::filesystem::path keptDetectionPath(const Drive& drive, const std::string& detector) {
  return drive.dir() / "cache" / ("detection_" + detector + ".csv");
}
std::filesystem::path keptDetectionKeyPath(std::filesystem::path csv) { return csv.replace_extension(".json"); }

/// What a kept detection must match to be used again: the detector and the
/// frames it saw (lag, first and last frame, how many, their size).
QJsonObject detectionKey(const Drive& drive, const FrameSource& src, const std::string& detector) {
  const cv::Size size = src.frameSize();
  return QJsonObject{{"version", 1},
                     {"detector", QString::fromStdString(detector)},
                     {"lag", drive.movementLag()},
                     {"first_frame", src.firstFrame()},
                     {"last_frame", src.lastFrame()},
                     {"frames", static_cast<qint64>(src.presentFrames().size())},
                     {"width", size.width},
                     {"height", size.height}};
}

/// Writes the detection and then its key, each atomically (a key never
/// describes a half-written file). @throws std::exception on failure
void keepDetection(const std::filesystem::path& csv, const std::vector<MovementEstimate>& estimates, int width,
                   const QJsonObject& key) {
  std::filesystem::create_directories(csv.parent_path());
  writeDetections(csv, estimates, width);
  QSaveFile file(QString::fromStdString(keptDetectionKeyPath(csv).string()));
  if (!file.open(QIODevice::WriteOnly) || file.write(QJsonDocument(key).toJson()) < 0 || !file.commit())
    throw std::runtime_error("cannot write " + keptDetectionKeyPath(csv).string() + ": " + file.errorString().toStdString());
}

/// The kept detection if its key matches `key`; none otherwise (or if unreadable).
std::optional<std::vector<MovementEstimate>> keptDetection(const std::filesystem::path& csv, const QJsonObject& key) {
  QFile file(QString::fromStdString(keptDetectionKeyPath(csv).string()));
  if (!std::filesystem::exists(csv) || !file.open(QIODevice::ReadOnly)) return std::nullopt;
  if (QJsonDocument::fromJson(file.readAll()).object() != key) return std::nullopt;
  std::vector<MovementEstimate> estimates;
  for (const DetectionRow& row : readDetections(csv)) estimates.push_back(row.estimate);
  return estimates;
}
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
  m_loader = new FrameLoader(kCacheFrames, this);
  auto arrived = [this](int f) {
    if (m_cache && m_shownFrame != m_frame && (f == m_frame || f == m_frame - m_drive->movementLag())) refreshFrames();
  };
  connect(m_loader, &FrameLoader::frameReady, this, arrived);
  connect(m_loader, &FrameLoader::frameFailed, this, [this, arrived](int f, const QString& message) {
    if (f == m_frame) statusBar()->showMessage(message, 10000);
    arrived(f);
  });

  m_assistant = new AppearanceAssistant(m_jobs, this);
  m_review = new ReviewQueue(m_jobs, this);
  m_suggester = new SuggestionLoader(this);
  // Dots come in bursts (accept, step, accept): refit once they pause.
  m_recalibrateTimer = new QTimer(this);
  m_recalibrateTimer->setSingleShot(true);
  m_recalibrateTimer->setInterval(400);
  connect(m_recalibrateTimer, &QTimer::timeout, this, &MainWindow::recalibrateDetection);
  connect(m_suggester, &SuggestionLoader::suggestionReady, this, &MainWindow::applySuggestion);

  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  m_tabs = new QTabWidget(central);
  m_tabs->setObjectName("paneTabs");
  m_tabs->setDocumentMode(true);
  m_tabs->setFocusPolicy(Qt::NoFocus);
  m_movement = new MovementPane(m_tabs);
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
  resize(1280, 860);
  restoreGeometry(m_settings->windowGeometry());
  restoreState(m_settings->windowState());
  showPane(0);
  updateStatus();
}

MainWindow::~MainWindow() = default;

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
    if (!m_drive) return reportError(tr("Open a drive first: labels are exported from a drive."));
    LabelExportDialog* d = labelExportDialog();
    d->show();
    d->raise();
  });
  connect(a->importLabels, &QAction::triggered, this, [this] {
    if (!m_drive) return reportError(tr("Open a drive first: labels are imported into a drive."));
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
    if (m_cache) showFrame(m_cache->source().firstFrame());
  });
  connect(a->lastFrame, &QAction::triggered, this, [this] {
    if (m_cache) showFrame(m_cache->source().lastFrame());
  });
  connect(a->nextAnnotated, &QAction::triggered, this, [this] { jumpAnnotated(1); });
  connect(a->previousAnnotated, &QAction::triggered, this, [this] { jumpAnnotated(-1); });
  connect(a->showMovementPane, &QAction::triggered, this, [this] { showPane(0); });
  connect(a->showRegionsPane, &QAction::triggered, this, [this] { showPane(1); });
  connect(a->showGridsPane, &QAction::triggered, this, [this] { showPane(kGridsPane); });
  connect(a->showEvaluatePane, &QAction::triggered, this, [this] { showPane(kEvaluatePane); });
  connect(a->detectMovement, &QAction::triggered, this, [this] { detectMovement(); });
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
    if (m_detected.empty())
      statusBar()->showMessage(
          tr("No detected movement to carry the mask by: detect movement (Ctrl+D) first, or copy it unshifted (P)."), 5000);
    else if (!m_crayon->carryPreviousMask([this](int from, int to) { return shiftBetween(from, to); }))
      statusBar()->showMessage(tr("No earlier region mask to carry."), 5000);
  });
  connect(a->startFromGrid, &QAction::triggered, this, [this] {
    if (!startMaskFromGrid()) statusBar()->showMessage(tr("No grids of this frame size yet: build them in the Grids tab."), 5000);
  });
  connect(a->classifierAssist, &QAction::toggled, this, [this](bool on) {
    m_assistant->setEnabled(on);
    if (!on) m_crayon->canvas()->setPrediction({});
    else if (m_cache && m_tabs->currentIndex() == kRegionsPane) m_assistant->frameShown(m_crayon->frame(), m_crayon->canvas()->mask());
  });
  connect(a->acceptPrediction, &QAction::triggered, this, [this] {
    if (!m_crayon->canvas()->acceptPrediction(tr("Accept classifier prediction")))
      statusBar()->showMessage(tr("No classifier prediction for this frame: switch on Classifier Assist and paint."), 5000);
  });
  connect(m_assistant, &AppearanceAssistant::predictionReady, this, [this](int frame, const cv::Mat& labels) {
    if (m_cache && frame == m_crayon->frame()) m_crayon->canvas()->setPrediction(labels);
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
    updateAutoLayer();
  });
  connect(a->learnFromCorrections, &QAction::toggled, m_review, &ReviewQueue::setLearnFromCorrections);
  // Learn from corrections: rebuild the grids from the hand masks (a job), then re-annotate (a job).
  connect(m_review, &ReviewQueue::relearnRequested, this, [this] {
    if (!m_drive || m_grids->buildFromDrive(QString::fromStdString(m_drive->dir().string())) == 0) m_review->relearnHandled();
    else statusBar()->showMessage(tr("Learning from the corrections: rebuilding the grids…"), 5000);
  });
  connect(m_grids, &GridsPane::gridsChanged, this, [this] {
    if (!m_review->relearnPending()) return;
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
  connect(m_movement, &MovementPane::dotsChanged, this, [this] {
    updateMarkers();
    updateStatus();
    updateGuidance();
    if (m_detectedBase) m_recalibrateTimer->start();
  });
  connect(m_movement, &MovementPane::saveFailed, this, &MainWindow::reportError);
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
  connect(m_crayon, &CrayonPane::masksChanged, this, [this] {
    updateMarkers();
    updateGuidance();
  });
  connect(m_crayon, &CrayonPane::saveFailed, this, &MainWindow::reportError);
  connect(m_crayon, &CrayonPane::brushSizeChanged, m_settings, &WorkbenchSettings::setBrushSize);
  connect(m_crayon, &CrayonPane::overlayOpacityChanged, m_settings, &WorkbenchSettings::setOverlayOpacity);

  connect(m_tabs, &QTabWidget::currentChanged, this, &MainWindow::showPane);
  connect(m_timeline, &TimelineWidget::frameRequested, this, &MainWindow::showFrame);
  connect(m_accel, &AccelPane::frameRequested, this, &MainWindow::showFrame);
  connect(m_settings, &WorkbenchSettings::changed, this, [this](const QString& key) {
    if (key == WorkbenchSettings::kRecentDrives) rebuildRecentMenu();
    if (key.startsWith("movement/")) applySettings();
  });
}

void MainWindow::applySettings() {
  m_classifier = MovementClassifier(m_settings->classBands());
  m_movement->setClassifier(m_classifier);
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
  if (regions && m_cache && m_assistant->isEnabled()) m_assistant->frameShown(m_crayon->frame(), m_crayon->canvas()->mask());
}

void MainWindow::showShortcutSheet() {
  if (!m_shortcutSheet) {
    m_shortcutSheet = new QDialog(this);
    m_shortcutSheet->setObjectName("shortcutSheet");
    m_shortcutSheet->setWindowTitle(tr("Keyboard Shortcuts"));
    auto* table = new QTableWidget(0, 3, m_shortcutSheet);
    table->setObjectName("shortcutTable");
    table->setHorizontalHeaderLabels({tr("Keys"), tr("Action"), tr("Where")});
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table->setSelectionMode(QAbstractItemView::NoSelection);
    table->verticalHeader()->hide();
    table->horizontalHeader()->setStretchLastSection(true);
    auto* layout = new QVBoxLayout(m_shortcutSheet);
    layout->addWidget(table);
    layout->addWidget(new QLabel(tr("Mouse: wheel zooms about the cursor, middle-drag or Alt+drag pans, "
                                    "Ctrl+wheel changes the brush size."),
                                 m_shortcutSheet));
    m_shortcutSheet->resize(620, 640);
  }
  // Generated from the window's actions, so the sheet lists exactly the keys
  // that work, including any changed since the last time it was shown.
  const QList<QAction*> movement = m_actions->movementActions();
  const QList<QAction*> crayon = m_actions->crayonActions();
  auto* table = m_shortcutSheet->findChild<QTableWidget*>("shortcutTable");
  table->setRowCount(0);
  for (QAction* x : findChildren<QAction*>()) {
    if (x->shortcuts().isEmpty()) continue;
    QStringList keys;
    for (const QKeySequence& k : x->shortcuts()) keys << k.toString(QKeySequence::NativeText);
    const QString where = movement.contains(x) ? tr("Movement tab") : crayon.contains(x) ? tr("Regions tab") : tr("Everywhere");
    const int row = table->rowCount();
    table->insertRow(row);
    table->setItem(row, 0, new QTableWidgetItem(keys.join(", ")));
    auto* name = new QTableWidgetItem(QString(x->text()).remove('&'));
    name->setToolTip(x->statusTip());
    table->setItem(row, 1, name);
    table->setItem(row, 2, new QTableWidgetItem(where));
  }
  table->resizeColumnsToContents();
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
  std::optional<Drive> drive;
  std::unique_ptr<FrameCache> cache;
  try {
    drive = Drive::open(dir.toStdString());
    cache = std::make_unique<FrameCache>(drive->openFrames(), kCacheFrames);
    // Read movement.csv now, so a malformed file is reported before any pane changes.
    const cv::Size size = cache->source().frameSize();
    AnnotationStore(drive->annotationsDir()).readMovement(size);
  } catch (const std::exception& e) {
    m_lastError = QString::fromLocal8Bit(e.what());
    statusBar()->showMessage(tr("Cannot open drive: %1").arg(m_lastError), 10000);
    if (!quiet) QMessageBox::critical(this, tr("Cannot open drive"), m_lastError);
    return false;
  }
  // The drive lock: another live workbench holding it is asked about (quiet: refused).
  std::optional<DriveLock> lock;
  std::error_code ec;
  const bool sameDrive = m_drive && std::filesystem::equivalent(m_drive->dir(), drive->dir(), ec);
  if (!sameDrive) {
    try {
      DriveLock l = DriveLock::acquire(drive->dir(), "digihead workbench");
      if (!l.held()) {
        const QString who = l.holder() ? QString::fromStdString(l.holder()->describe()) : tr("another program");
        m_lastError = tr("The drive is open in another workbench: %1.").arg(who);
        if (quiet || QMessageBox::question(this, tr("Drive in use"),
                                           tr("%1\nOpen it anyway? Two workbenches saving the same annotations "
                                              "overwrite each other's work.")
                                               .arg(m_lastError)) != QMessageBox::Yes) {
          statusBar()->showMessage(m_lastError, 10000);
          return false;
        }
        l = DriveLock::acquire(drive->dir(), "digihead workbench", true);
      }
      lock = std::move(l);
    } catch (const std::exception& e) {  // a read-only folder: open it unlocked
      statusBar()->showMessage(tr("Opened without a lock: %1").arg(QString::fromLocal8Bit(e.what())), 10000);
    }
  }
  // Unsaved painting is asked about as on closing (Save / Discard / Cancel),
  // once the new drive is known to open. Quiet with no prompt set (the
  // command line, grabs): saved without asking.
  if (!quiet || m_unsavedPrompt) {
    if (!resolveUnsaved()) return false;
  } else {
    m_crayon->saveIfModified();
  }
  const cv::Size size = cache->source().frameSize();
  const QSize qsize(size.width, size.height);
  const AnnotationStore store(drive->annotationsDir());
  try {
    m_movement->setStore(store, qsize, drive->movementLag());
  } catch (const std::exception& e) {  // changed on disk since the check above
    m_movement->setStore(std::nullopt, {}, drive->movementLag());
    reportError(QString::fromLocal8Bit(e.what()));
  }
  m_crayon->setStore(store, AnnotationStore(drive->annotationsDir() / "recovery"), qsize);
  resetCrayonModes();
  m_lastError.clear();
  m_drive = std::move(drive);
  m_cache = std::move(cache);
  if (!sameDrive) m_lock = std::move(lock);  // releases the previous drive's lock
  m_loader->setSource(m_cache->source());
  m_suggester->setDrive(*m_drive, m_cache->source(), detectorOfVisualMethod(m_detectMethod));
  m_vectorFrame.reset();
  m_assistant->setDrive(*m_drive, [this](int f) {
    const int width = m_cache ? m_cache->source().frameSize().width : 640;
    return m_classifier.classify(shiftOf(f).value_or(0.0), width);
  });
  m_review->setDrive(*m_drive);
  m_settings->addRecentDrive(dir);
  m_detected.clear();
  m_detectedBase.reset();
  m_detectionCalibration.reset();
  m_recalibrateTimer->stop();
  if (m_detectJob) m_jobs->cancel(m_detectJob);
  m_detectJob = 0;
  if (m_recalibrateJob) m_jobs->cancel(m_recalibrateJob);
  m_recalibrateJob = 0;
  m_movement->clearSuggestions();
  m_timeline->setDetectedClasses({}, m_classifier.bandsPerSide());
  m_skippedNote.clear();
  loadKeptDetection();
  m_grids->setDrive(QString::fromStdString(m_drive->dir().string()));
  for (const QString& d : m_settings->recentDrives()) m_evaluate->addDriveChoice(d);
  m_evaluate->setTrainDrive(QString::fromStdString(m_drive->dir().string()));
  m_evaluate->setTestDrive(QString::fromStdString(m_drive->dir().string()));
  setWindowTitle(tr("DigiHead Workbench — %1").arg(QString::fromStdString(m_drive->name())));
  const FrameSource& src = m_cache->source();
  m_timeline->setRange(src.firstFrame(), src.lastFrame());
  m_accel->clear(tr("Loading the accelerometer (accel.csv)…"));
  loadAccelerometer();
  m_frame = m_shownFrame = src.firstFrame() - 1;  // force a full refresh
  showFrame(src.firstFrame());
  updateMarkers();
  updateGuidance();

  const std::vector<int> recoverable = m_crayon->recoverableFrames();
  if (!recoverable.empty() && !quiet) {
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
  return true;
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
  const std::filesystem::path path = m_drive->accelPath();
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
  if (!m_cache) return;
  const FrameSource& src = m_cache->source();
  frame = std::clamp(frame, src.firstFrame(), src.lastFrame());
  if (frame == m_frame) return;
  m_frame = frame;
  m_timeline->setCurrent(frame);
  m_accel->setCurrent(frame);
  updateStatus();
  refreshFrames();
}

void MainWindow::refreshFrames() {
  const FrameSource& src = m_cache->source();
  const int frame = m_frame;
  const int lag = m_drive->movementLag();
  const int before = frame - lag;
  // A frame is ready when it is decoded, absent from the drive, or failed to decode (shown blank).
  auto ready = [&](int f) { return f < src.firstFrame() || !src.has(f) || m_loader->isCached(f) || !m_loader->error(f).isEmpty(); };
  // Next frames first (the usual direction), then the other ways a key can go.
  const std::vector<int> guesses = {frame + 1, frame + 1 - lag, frame + 2, frame + 2 - lag, frame - 1, frame - 1 - lag,
                                    frame + 10, frame + 10 - lag, frame - 10, frame - 10 - lag};
  if (!ready(frame) || !ready(before)) {
    // Keep showing the previous frame; the loader calls back when these arrive.
    m_loader->request({frame, before}, guesses);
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
  if (!m_cache) return;
  // Only the visible one: recolouring a grid costs a few milliseconds.
  if (m_tabs->currentIndex() == kGridsPane) m_grids->setCurrentFrame(m_shownFrame, m_shownImage, shiftOf(m_shownFrame));
  if (m_tabs->currentIndex() == kEvaluatePane) m_evaluate->setPreviewFrame(m_shownFrame, m_shownImage, shiftOf(m_shownFrame));
}

std::optional<double> MainWindow::shiftOf(int frame) const {
  if (!m_cache) return std::nullopt;
  if (const MovementDot* d = m_movement->dots().find(frame)) return d->x - imageCentre(m_cache->source().frameSize()).x;
  const auto it = m_detected.find(frame);
  if (it != m_detected.end() && it->second.valid()) return it->second.shiftX;
  return std::nullopt;
}

double MainWindow::shiftBetween(int from, int to) const {
  if (!m_drive || to <= from) return 0;
  const double lag = std::max(1, m_drive->movementLag());
  double dx = 0;
  for (auto it = m_detected.upper_bound(from); it != m_detected.end() && it->first <= to; ++it)
    if (it->second.valid()) dx += it->second.shiftX / lag;
  return dx;
}

void MainWindow::setDetectedMovement(const std::vector<MovementEstimate>& estimates) {
  m_detected.clear();
  m_movement->clearSuggestions();
  m_vectorFrame.reset();
  std::map<int, MovementClass> classes;
  const int width = m_cache ? m_cache->source().frameSize().width : 640;
  for (const MovementEstimate& e : estimates) {
    m_detected[e.frame] = e;
    if (!e.valid()) continue;
    classes[e.frame] = m_classifier.classify(e.shiftX, width);
    m_movement->setSuggestion(e.frame, MovementSuggestion{e, {}});
  }
  m_timeline->setDetectedClasses(std::move(classes), m_classifier.bandsPerSide());
  std::map<int, double> confidence;
  for (const auto& [f, e] : m_detected)
    if (e.valid()) confidence.emplace(f, e.confidence);
  m_review->setMovementConfidence(std::move(confidence));
  updateGuidance();
  updateStatus();
  updateSidePanes();
  requestSuggestion();
}

void MainWindow::requestSuggestion() {
  // Only the movement pane draws vectors; painting regions costs no detection.
  if (!m_cache || m_tabs->currentIndex() != kMovementPane || !m_movement->showSuggestion()) return;
  if (m_vectorFrame == m_shownFrame) return;
  m_suggester->request(m_shownFrame);
}

void MainWindow::applySuggestion(int frame, const MovementSuggestion& s) {
  if (!m_cache) return;
  // Vectors are kept for one frame only (a few hundred per frame add up over a
  // drive); the others keep their estimate, which is all accepting needs.
  if (m_vectorFrame && *m_vectorFrame != frame) {
    const auto it = m_detected.find(*m_vectorFrame);
    if (it != m_detected.end() && it->second.valid())
      m_movement->setSuggestion(*m_vectorFrame, MovementSuggestion{it->second, {}});
    else
      m_movement->clearSuggestion(*m_vectorFrame);
  }
  m_vectorFrame = frame;
  // A drive-wide detection's estimate stays the suggestion (the same value when
  // the same detector made it); this adds the vectors behind it.
  MovementSuggestion shown = s;
  if (const auto it = m_detected.find(frame); it != m_detected.end()) shown.estimate = it->second;
  if (shown.estimate.valid()) m_movement->setSuggestion(frame, shown);
}

int MainWindow::detectMovement(const std::string& method) {
  if (!m_drive) return 0;
  if (method != m_detectMethod) {
    m_detectMethod = method;
    m_suggester->setDrive(*m_drive, m_cache->source(), detectorOfVisualMethod(method));
    m_vectorFrame.reset();
  }
  if (m_detectJob) m_jobs->cancel(m_detectJob);
  const Drive drive = *m_drive;
  CalibratedMethodOptions options;
  options.detection.workers = m_jobs->maxWorkers();  // the GUI thread keeps a core of its own
  // As the CLI does: an unreadable frame is skipped (no estimate) and
  // reported, instead of failing the whole drive.
  auto unreadable = std::make_shared<UnreadableFrames>(UnreadableFramePolicy::Skip);
  options.detection.unreadable = unreadable.get();
  m_skippedNote.clear();
  // Kept in the drive's cache/ for the next session (openDrive reloads it while its key matches).
  const std::filesystem::path kept = keptDetectionPath(*m_drive, detectorOfVisualMethod(method));
  const QJsonObject key = detectionKey(*m_drive, m_cache->source(), detectorOfVisualMethod(method));
  const int width = m_cache->source().frameSize().width;
  auto keepError = std::make_shared<QString>();
  auto out = std::make_shared<std::vector<MovementEstimate>>();
  const std::filesystem::path dir = m_drive->dir();
  // A calibrated method runs its base detector; the gains are fitted
  // afterwards, and again whenever the dots change (recalibrateDetection).
  const bool calibrated = isCalibratedMethod(method);
  const std::string detector = detectorOfVisualMethod(method);
  m_detectJob = m_jobs->start(
      tr("Detecting movement"),
      [drive, detector, options, out, unreadable, kept, key, width, keepError](const JobControl& job) {
        *out = visualMethodEstimates(drive, detector, FrameRange{}, options, job);
        try {
          keepDetection(kept, *out, width, key);
        } catch (const std::exception& e) {  // the detection stands; only the next session detects again
          *keepError = QString::fromLocal8Bit(e.what());
        }
        return QVariant(static_cast<qulonglong>(out->size()));
      },
      [this, out, dir, method, calibrated, unreadable, keepError](const JobResult& r) {
        m_detectJob = 0;
        if (!m_drive || m_drive->dir() != dir) return;  // another drive was opened meanwhile
        if (r.outcome == JobResult::Outcome::Failed) reportError(r.error);
        if (r.outcome != JobResult::Outcome::Finished) return;
        m_skippedNote = skippedFramesNote(*unreadable);
        if (!keepError->isEmpty()) m_skippedNote += tr(" — not kept for the next session: %1").arg(*keepError);
        m_detectionCalibration.reset();
        m_detectedBase.reset();
        if (calibrated) {
          m_detectedBase = std::move(out);
          recalibrateDetection();
          return;
        }
        setDetectedMovement(*out);
        statusBar()->showMessage(
            tr("Movement detected on %1 frames (%2).").arg(out->size()).arg(QString::fromStdString(method)) + m_skippedNote,
            m_skippedNote.isEmpty() ? 5000 : 15000);
      });
  return m_detectJob;
}

QString MainWindow::skippedFramesNote(const UnreadableFrames& unreadable) {
  const std::vector<SkippedFrame> skipped = unreadable.skipped();
  if (skipped.empty()) return {};
  constexpr std::size_t kListed = 10;
  QStringList frames;
  for (std::size_t i = 0; i < skipped.size() && i < kListed; ++i) frames << QString::number(skipped[i].frame);
  if (skipped.size() > kListed) frames << QStringLiteral("…");
  if (skipped.size() == 1) return tr(" — skipped 1 unreadable frame: %1").arg(frames.join(", "));
  return tr(" — skipped %1 unreadable frames: %2").arg(skipped.size()).arg(frames.join(", "));
}

void MainWindow::loadKeptDetection() {
  const std::string detector = detectorOfVisualMethod(m_detectMethod);
  const std::filesystem::path csv = keptDetectionPath(*m_drive, detector);
  if (!std::filesystem::exists(csv)) return;
  const QJsonObject key = detectionKey(*m_drive, m_cache->source(), detector);
  auto out = std::make_shared<std::optional<std::vector<MovementEstimate>>>();
  const std::filesystem::path dir = m_drive->dir();
  const std::string method = m_detectMethod;
  m_jobs->start(
      tr("Loading the kept detection"),
      [csv, key, out](const JobControl&) {
        *out = keptDetection(csv, key);
        return QVariant(static_cast<qulonglong>(*out ? (*out)->size() : 0));
      },
      [this, out, dir, method, csv](const JobResult& r) {
        // Not if another drive was opened, a detection started or the method changed meanwhile.
        if (!m_drive || m_drive->dir() != dir || m_detectJob || method != m_detectMethod || !m_detected.empty()) return;
        if (r.outcome == JobResult::Outcome::Failed) {  // a damaged file: detect again
          statusBar()->showMessage(tr("The kept detection cannot be read (%1): detect movement again.").arg(r.error), 10000);
          return;
        }
        if (r.outcome != JobResult::Outcome::Finished || !*out) return;
        if (isCalibratedMethod(method)) {
          m_detectedBase = std::make_shared<const std::vector<MovementEstimate>>(std::move(**out));
          recalibrateDetection();
          return;
        }
        setDetectedMovement(**out);
        statusBar()->showMessage(tr("Movement detection of the last session (%1).").arg(QString::fromStdString(csv.string())), 5000);
      });
}

void MainWindow::recalibrateDetection() {
  if (!m_drive || !m_cache || !m_detectedBase) return;
  if (m_recalibrateJob) m_jobs->cancel(m_recalibrateJob);
  // The dots as they are now (the pane may change them while the job runs);
  // the base is shared, never changed.
  const std::vector<GoldMovement> gold = goldFromDots(m_movement->dots(), m_cache->source().frameSize());
  const auto base = m_detectedBase;
  auto result = std::make_shared<std::pair<MovementCalibration, std::vector<MovementEstimate>>>();
  const std::filesystem::path dir = m_drive->dir();
  // Fitted on all dots (no folds: these are suggestions, not scores), so on
  // every frame without a dot it is exactly core's klt-cal.
  m_recalibrateJob = m_jobs->start(
      tr("Recalibrating movement"),
      [gold, base, result](const JobControl&) {  // milliseconds even on an hour-long drive
        result->first = MovementCalibration::fit(gold, *base);
        result->second = result->first.apply(*base);
        return QVariant(static_cast<qulonglong>(result->second.size()));
      },
      [this, result, dir](const JobResult& r) {
        m_recalibrateJob = 0;
        if (!m_drive || m_drive->dir() != dir || !m_detectedBase) return;
        if (r.outcome == JobResult::Outcome::Failed) reportError(r.error);
        if (r.outcome != JobResult::Outcome::Finished) return;
        m_detectionCalibration = result->first;
        ++m_recalibrations;
        setDetectedMovement(result->second);
        const MovementCalibration& c = result->first;
        statusBar()->showMessage(tr("Movement on %1 frames (%2: gains %3 / %4 from %5 dots).")
                                     .arg(result->second.size())
                                     .arg(QString::fromStdString(m_detectMethod))
                                     .arg(c.rotationGain(), 0, 'f', 3)
                                     .arg(c.parallaxGain(), 0, 'f', 3)
                                     .arg(c.dots()) +
                                     m_skippedNote,
                                 m_skippedNote.isEmpty() ? 5000 : 15000);
      });
}

std::vector<int> MainWindow::framesDue(bool regions) const {
  if (!m_cache) return {};
  std::map<int, MovementClass> classes;
  const int width = m_cache->source().frameSize().width;
  for (const auto& [f, e] : m_detected)
    if (e.valid()) classes[f] = m_classifier.classify(e.shiftX, width);
  const std::vector<int> due = m_schedule.dueFrames(m_cache->source().presentFrames(), m_cache->source().firstFrame(), classes);
  std::set<int> done;
  if (regions) {
    const std::vector<int> masks = AnnotationStore(m_drive->annotationsDir()).maskFrames();
    done.insert(masks.begin(), masks.end());
    return AnnotationSchedule::remaining(due, done);
  }
  // A dot needs frame t − lag: where it is not in the drive (the first lag
  // frames, a gap) no dot can be placed, so none is due.
  const FrameSource& src = m_cache->source();
  const int lag = m_drive->movementLag();
  std::vector<int> placeable;
  for (int f : due)
    if (f - lag >= src.firstFrame() && src.has(f - lag)) placeable.push_back(f);
  for (const auto& [f, d] : m_movement->dots().dots()) done.insert(f);
  return AnnotationSchedule::remaining(placeable, done);
}

bool MainWindow::goToNextDue() {
  const std::optional<int> f = AnnotationSchedule::next(framesDue(m_tabs->currentIndex() == kRegionsPane), m_frame);
  if (!f) return false;
  showFrame(*f);
  return true;
}

QString MainWindow::guidanceText() const { return m_dueLabel->text(); }

void MainWindow::updateGuidance() {
  if (!m_cache) {
    m_dueLabel->clear();
    return;
  }
  const std::size_t dots = framesDue(false).size(), regions = framesDue(true).size();
  m_dueLabel->setText(tr("Due: %1 dots, %2 regions%3")
                          .arg(dots)
                          .arg(regions)
                          .arg(m_detected.empty() ? tr(" (detect movement for the turns)") : QString()));
}

bool MainWindow::startMaskFromGrid() {
  const std::optional<PGridSet>& set = m_grids->grids();
  if (!m_cache || !set || set->empty() || set->size() != m_cache->source().frameSize()) return false;
  const cv::Size size = set->size();
  const MovementClass c = set->classifier().classify(shiftOf(m_crayon->frame()).value_or(0.0), size.width);
  const CellLayout layout{size, m_grids->cellSize()};
  const cv::Mat labels =
      expandCells(classifyCells(set->effectiveCells(c, layout.cell), layout, ThresholdRule(0.9), GridWeights{}), layout);
  return m_crayon->startFrom(labels, tr("Start from the %1 grid").arg(QString::fromStdString(set->classifier().name(c))));
}

bool MainWindow::waitForFrame(int timeoutMs) {
  if (!framePending()) return true;
  QEventLoop loop;
  QTimer timer;
  timer.setSingleShot(true);
  connect(&timer, &QTimer::timeout, &loop, &QEventLoop::quit);
  connect(this, &MainWindow::frameShown, &loop, [this, &loop] {
    if (!framePending()) loop.quit();
  });
  timer.start(timeoutMs);
  loop.exec();
  return !framePending();
}

void MainWindow::step(int frames) { showFrame(m_frame + frames); }

void MainWindow::jumpAnnotated(int direction) {
  if (!m_drive) return;
  std::vector<int> frames;
  if (m_tabs->currentIndex() == 0) {
    for (const auto& [f, dot] : m_movement->dots().dots()) frames.push_back(f);
  } else {
    frames = AnnotationStore(m_drive->annotationsDir()).maskFrames();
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
  if (!m_drive) return;
  std::set<int> dots;
  for (const auto& [f, d] : m_movement->dots().dots()) dots.insert(f);
  m_timeline->setMovementMarks(std::move(dots));
  std::vector<int> masks = AnnotationStore(m_drive->annotationsDir()).maskFrames();
  m_timeline->setRegionMarks(std::set<int>(masks.begin(), masks.end()));
  m_review->setHandFrames(std::move(masks));
}

void MainWindow::updateAutoLayer() {
  CrayonCanvas* canvas = m_crayon->canvas();
  const int frame = m_crayon->frame();
  // A hand mask always wins: where one is saved, the auto layer is not shown.
  if (!m_drive || !m_actions->showAutoLayer->isChecked() || !m_review->hasAuto(frame) ||
      std::filesystem::exists(AnnotationStore(m_drive->annotationsDir()).maskPath(frame))) {
    canvas->setAutoLayer({}, {});
    return;
  }
  canvas->setAutoLayer(m_review->autoMask(frame), m_review->autoConfidence(frame));
}

std::vector<Annotator> MainWindow::availableAnnotators() const {
  std::vector<Annotator> out;
  const std::optional<PGridSet>& set = m_grids->grids();
  if (m_cache && set && !set->empty() && set->size() == m_cache->source().frameSize()) out.push_back(Annotator::Grid);
  if (const AppearanceModel* model = m_assistant->model()) {
    out.push_back(Annotator::Classifier);
    if (model->hasPrior()) out.push_back(Annotator::Combined);
  }
  return out;
}

void MainWindow::chooseAnnotator() {
  if (!m_drive) return;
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
  if (!m_drive || !m_cache) return 0;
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
  FrameShifts shifts;
  for (const auto& [f, e] : m_detected)
    if (e.valid()) shifts[f] = e.shiftX;
  const double centre = imageCentre(m_cache->source().frameSize()).x;
  for (const auto& [f, dot] : m_movement->dots().dots()) shifts[f] = dot.x - centre;
  return m_review->annotate(std::move(annotator), std::move(shifts));
}

bool MainWindow::acceptAutoMask() {
  if (!m_drive) return false;
  const int frame = m_crayon->frame();
  if (std::filesystem::exists(AnnotationStore(m_drive->annotationsDir()).maskPath(frame))) {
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

bool MainWindow::goToDoubtful(int direction) {
  if (!m_drive) return false;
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
  if (!m_cache) {
    m_frameLabel->setText(tr("No drive open — File ▸ Open Drive, or drop a drive folder here"));
    m_classLabel->clear();
    return;
  }
  const FrameSource& src = m_cache->source();
  QString text = tr("Frame %1 / %2").arg(m_frame).arg(src.lastFrame());
  if (!src.has(m_frame)) text += tr(" — missing from the drive");
  m_frameLabel->setText(text);
  const MovementDot* d = m_movement->dots().find(m_frame);
  if (d) {
    const cv::Size size = src.frameSize();
    const double shift = d->x - imageCentre(size).x;
    m_classLabel->setText(tr("Class %1 (dot)").arg(QString::fromStdString(m_classifier.name(m_classifier.classify(shift, size.width)))));
  } else {
    m_classLabel->setText(tr("Class —"));
  }
}

RecordDialog* MainWindow::recordDialog() {
  if (!m_record) {
    m_record = new RecordDialog(this);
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
  if (m_drive) m_labelExport->setDrive(QString::fromStdString(m_drive->dir().string()));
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
  if (m_drive) m_labelImport->setDrive(QString::fromStdString(m_drive->dir().string()));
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
          statusBar()->showMessage(tr("Exported %1 masks into %2").arg(r.value.toULongLong()).arg(out), 10000);
        else if (r.outcome == JobResult::Outcome::Failed) reportError(r.error);
      });
}

int MainWindow::startLabelImport(const LabelImportParams& params) {
  if (!m_drive) return 0;
  m_crayon->saveIfModified();  // the import may replace the current frame's mask (with overwrite)
  LabelImportParams p = params;
  p.drive = m_drive->dir();
  p.out.clear();
  p.lockDrive = false;  // this workbench holds the drive's lock
  p.workers = m_jobs->maxWorkers();
  return m_jobs->start(
      tr("Importing labels"),
      [p](const JobControl& job) { return QVariant(static_cast<qulonglong>(importLabels(p, job).masks)); },
      [this](const JobResult& r) {
        if (r.outcome == JobResult::Outcome::Finished) {
          updateMarkers();
          refreshFrames();  // the current mask was saved before: this reloads it from disk
          statusBar()->showMessage(tr("Imported %1 masks").arg(r.value.toULongLong()), 10000);
        } else if (r.outcome == JobResult::Outcome::Failed) {
          reportError(r.error);
        }
      });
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
  m_jobs->cancelAll();
  if (m_lock) m_lock->release();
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
