#include "main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMimeData>
#include <QStatusBar>
#include <QTabWidget>
#include <QToolBar>
#include <QUndoGroup>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <filesystem>

#include "accel_pane.h"
#include "common/image_geometry.h"
#include "crayon_pane.h"
#include "frame_view.h"
#include "image_convert.h"
#include "job_runner.h"
#include "job_status_widget.h"
#include "movement_pane.h"
#include "timeline_widget.h"
#include "workbench_actions.h"
#include "workbench_settings.h"

namespace digihead {

namespace {
constexpr std::size_t kCacheFrames = 64;  // ~60 MB of 640×480 colour frames
/// Accepting a suggestion moves on by the thesis's sampling step while turning.
constexpr int kAcceptStep = 10;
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
  m_prefetchPool.setMaxThreadCount(1);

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
  statusBar()->addWidget(m_frameLabel, 1);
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

MainWindow::~MainWindow() { stopPrefetch(); }

void MainWindow::stopPrefetch() {
  ++*m_prefetchGeneration;
  m_prefetchPool.waitForDone();
}

void MainWindow::prefetchAround(int frame) {
  if (!m_cache) return;
  const int generation = ++*m_prefetchGeneration;
  const int lag = m_drive->movementLag();
  // Next frames first (the usual direction), then the other ways a key can go.
  const std::vector<int> frames = {frame + 1, frame + 2, frame - 1, frame + 1 - lag, frame + 10, frame + 10 - lag, frame - 10};
  FrameCache* cache = m_cache.get();
  auto current = m_prefetchGeneration;
  m_prefetchPool.start([cache, frames, generation, current] {
    for (int f : frames) {
      if (current->load() != generation) return;  // the user moved on: these guesses are stale
      if (!cache->source().has(f)) continue;
      try {
        cache->get(f, FrameMode::Color);
      } catch (const std::exception&) {
        // The GUI reports a bad frame when it is shown; a guess stays silent.
      }
    }
  });
}

void MainWindow::createMenus() {
  WorkbenchActions* a = m_actions;
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(a->openDrive);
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

  QMenu* nav = menuBar()->addMenu(tr("&Navigate"));
  for (QAction* x : {a->previousFrame, a->nextFrame, a->back10, a->forward10, a->back100, a->forward100, a->firstFrame,
                     a->lastFrame, a->previousAnnotated, a->nextAnnotated})
    nav->addAction(x);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(a->showMovementPane);
  view->addAction(a->showRegionsPane);
  view->addAction(m_accelDock->toggleViewAction());
  view->addSeparator();
  view->addAction(a->showBands);
  view->addAction(a->hideOverlay);
  view->addAction(a->resetZoom);

  QMenu* crayon = menuBar()->addMenu(tr("&Crayon"));
  for (QAction* x : {a->toolSafe, a->toolUnsafe, a->toolEraser, a->fillClosedStrokes, a->brushSmaller, a->brushLarger})
    crayon->addAction(x);

  QToolBar* tools = m_crayon->toolBar();
  for (QAction* x : {a->toolSafe, a->toolUnsafe, a->toolEraser, a->fillClosedStrokes, a->hideOverlay, a->copyPreviousMask})
    tools->addAction(x);

  // Menu-less actions still need a widget to be active as shortcuts.
  addActions(a->all());
  rebuildRecentMenu();
}

void MainWindow::wireActions() {
  WorkbenchActions* a = m_actions;
  connect(a->openDrive, &QAction::triggered, this, &MainWindow::chooseDrive);
  connect(a->quit, &QAction::triggered, this, &QWidget::close);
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
  });
  connect(m_movement, &MovementPane::saveFailed, this, &MainWindow::reportError);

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
  connect(a->copyPreviousMask, &QAction::triggered, m_crayon, &CrayonPane::copyPreviousMask);
  connect(m_crayon, &CrayonPane::masksChanged, this, &MainWindow::updateMarkers);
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
  const bool movement = index == 0;
  for (QAction* x : m_actions->movementActions()) x->setEnabled(movement);
  for (QAction* x : m_actions->crayonActions()) x->setEnabled(!movement);
  m_undoGroup->setActiveStack(movement ? m_movement->undoStack() : m_crayon->undoStack());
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
  if (!m_crayon->saveIfModified() && !quiet) {
    if (QMessageBox::question(this, tr("Region mask not saved"),
                              tr("The current region mask could not be saved. Open another drive anyway?")) !=
        QMessageBox::Yes)
      return false;
  }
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
  m_lastError.clear();
  stopPrefetch();  // the worker holds the old cache
  m_drive = std::move(drive);
  m_cache = std::move(cache);
  m_settings->addRecentDrive(dir);
  setWindowTitle(tr("DigiHead Workbench — %1").arg(QString::fromStdString(m_drive->name())));
  const FrameSource& src = m_cache->source();
  m_timeline->setRange(src.firstFrame(), src.lastFrame());
  m_accel->setStream(AccelStream{});
  loadAccelerometer();
  m_frame = src.firstFrame() - 1;  // force a full refresh
  showFrame(src.firstFrame());
  updateMarkers();

  const std::vector<int> recoverable = m_crayon->recoverableFrames();
  if (!recoverable.empty() && !quiet) {
    const int f = recoverable.front();
    if (QMessageBox::question(this, tr("Recover unsaved work"),
                              tr("Region painting on frame %1 was not saved when the workbench last closed. "
                                 "Restore it?")
                                  .arg(f)) == QMessageBox::Yes) {
      showPane(1);
      showFrame(f);
      m_crayon->restoreRecovery();
    } else {
      m_crayon->discardRecovery();
    }
  }
  return true;
}

void MainWindow::loadAccelerometer() {
  const int generation = ++m_accelJob;
  const std::filesystem::path path = m_drive->accelPath();
  if (!std::filesystem::exists(path)) return;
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
        else if (r.outcome == JobResult::Outcome::Failed) reportError(r.error);
      });
}

void MainWindow::showFrame(int frame) {
  if (!m_cache) return;
  const FrameSource& src = m_cache->source();
  frame = std::clamp(frame, src.firstFrame(), src.lastFrame());
  if (frame == m_frame) return;
  m_frame = frame;
  auto load = [&](int f) -> QImage {
    if (!src.has(f)) return {};
    try {
      return toQImage(m_cache->get(f, FrameMode::Color));
    } catch (const std::exception& e) {
      statusBar()->showMessage(QString::fromLocal8Bit(e.what()), 10000);
      return {};
    }
  };
  const QImage current = load(frame);
  const int lag = m_drive->movementLag();
  const QImage previous = frame - lag >= src.firstFrame() ? load(frame - lag) : QImage();
  m_movement->setFrames(frame, previous, current);
  m_crayon->setFrame(frame, current);
  m_timeline->setCurrent(frame);
  m_accel->setCurrent(frame);
  updateStatus();
  prefetchAround(frame);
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
  const std::vector<int> masks = AnnotationStore(m_drive->annotationsDir()).maskFrames();
  m_timeline->setRegionMarks(std::set<int>(masks.begin(), masks.end()));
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
  auto save = [&](QWidget* w, const QString& name) {
    const QString path = QDir(dir).filePath(name);
    if (w->grab().save(path)) written << path;
  };
  const int tab = m_tabs->currentIndex();
  showPane(0);
  save(m_movement, "movement.png");
  showPane(1);
  save(m_crayon, "regions.png");
  save(m_accel, "accelerometer.png");
  save(m_timeline, "timeline.png");
  showPane(tab);
  save(this, "window.png");
  return written;
}

}  // namespace digihead
