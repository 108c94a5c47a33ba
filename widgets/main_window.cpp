#include "main_window.h"

#include <QFileDialog>
#include <QKeyEvent>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSlider>
#include <QStatusBar>
#include <QVBoxLayout>

#include "frame_view.h"
#include "image_convert.h"

namespace digihead {

namespace {
constexpr std::size_t kCacheFrames = 64;  // ~60 MB of 640×480 colour frames
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("DigiHead Workbench"));
  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  m_view = new FrameView(central);
  m_slider = new QSlider(Qt::Horizontal, central);
  m_slider->setEnabled(false);
  layout->addWidget(m_view, 1);
  layout->addWidget(m_slider);
  setCentralWidget(central);
  m_status = new QLabel(this);
  statusBar()->addWidget(m_status, 1);

  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open Drive…"), this, &MainWindow::chooseDrive);
  open->setObjectName("actionOpenDrive");
  open->setShortcut(QKeySequence::Open);
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setObjectName("actionQuit");
  quit->setShortcut(QKeySequence::Quit);

  connect(m_slider, &QSlider::valueChanged, this, &MainWindow::showFrame);
  resize(1024, 720);
}

MainWindow::~MainWindow() = default;

void MainWindow::chooseDrive() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Open Drive"));
  if (!dir.isEmpty()) openDrive(dir);
}

bool MainWindow::openDrive(const QString& dir, bool quiet) {
  try {
    Drive d = Drive::open(dir.toStdString());
    auto cache = std::make_unique<FrameCache>(d.openFrames(), kCacheFrames);
    m_drive = std::move(d);
    m_cache = std::move(cache);
  } catch (const std::exception& e) {
    m_lastError = QString::fromStdString(e.what());
    if (!quiet) QMessageBox::critical(this, tr("Cannot open drive"), m_lastError);
    return false;
  }
  m_lastError.clear();
  setWindowTitle(tr("DigiHead Workbench — %1").arg(QString::fromStdString(m_drive->name())));
  const FrameSource& src = m_cache->source();
  m_slider->blockSignals(true);
  m_slider->setRange(src.firstFrame(), src.lastFrame());
  m_slider->setValue(src.firstFrame());
  m_slider->blockSignals(false);
  m_slider->setEnabled(true);
  showFrame(src.firstFrame());
  return true;
}

void MainWindow::showFrame(int frame) {
  if (!m_cache) return;
  const FrameSource& src = m_cache->source();
  frame = std::clamp(frame, src.firstFrame(), src.lastFrame());
  m_frame = frame;
  if (m_slider->value() != frame) m_slider->setValue(frame);
  if (!src.has(frame)) {
    m_view->setImage({});
    m_status->setText(tr("frame %1 — missing from the drive").arg(frame));
    return;
  }
  try {
    m_view->setImage(toQImage(m_cache->get(frame, FrameMode::Color)));
    m_status->setText(tr("frame %1 of %2..%3").arg(frame).arg(src.firstFrame()).arg(src.lastFrame()));
  } catch (const std::exception& e) {
    m_view->setImage({});
    m_status->setText(QString::fromStdString(e.what()));
  }
}

void MainWindow::step(int frames) { showFrame(m_frame + frames); }

void MainWindow::keyPressEvent(QKeyEvent* e) {
  const int mult = (e->modifiers() & Qt::ShiftModifier) ? 10 : 1;
  switch (e->key()) {
    case Qt::Key_Right: step(mult); break;
    case Qt::Key_Left: step(-mult); break;
    case Qt::Key_PageDown: step(100); break;
    case Qt::Key_PageUp: step(-100); break;
    case Qt::Key_Home: if (m_cache) showFrame(m_cache->source().firstFrame()); break;
    case Qt::Key_End: if (m_cache) showFrame(m_cache->source().lastFrame()); break;
    default: QMainWindow::keyPressEvent(e); return;
  }
}

}  // namespace digihead
