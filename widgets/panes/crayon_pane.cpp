#include "panes/crayon_pane.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QSpinBox>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <cmath>
#include <filesystem>

#include "actions/workbench_settings.h"
#include "annotate/mask_propagation.h"

namespace digihead {

namespace {
constexpr int kRecoveryIntervalMs = 5000;
}

CrayonPane::CrayonPane(QWidget* parent) : QWidget(parent) {
  setObjectName("crayonPane");
  m_canvas = new CrayonCanvas(this);
  m_canvas->setObjectName("crayonCanvas");
  m_toolBar = new QToolBar(tr("Crayon"), this);
  m_toolBar->setObjectName("crayonToolBar");
  m_toolBar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  m_toolBar->setIconSize(QSize(18, 18));

  m_brush = new QSpinBox(this);
  m_brush->setObjectName("crayonBrushSize");
  m_brush->setRange(WorkbenchSettings::kMinBrushSize, WorkbenchSettings::kMaxBrushSize);
  m_brush->setSuffix(tr(" px"));
  m_brush->setToolTip(tr("Brush diameter ([ and ], or Ctrl+wheel)"));
  m_brush->setFocusPolicy(Qt::ClickFocus);
  m_brush->setValue(m_canvas->brushSize());
  m_opacity = new QSlider(Qt::Horizontal, this);
  m_opacity->setObjectName("crayonOpacitySlider");
  m_opacity->setRange(0, 100);
  m_opacity->setValue(static_cast<int>(m_canvas->overlayOpacity() * 100));
  m_opacity->setFixedWidth(120);
  m_opacity->setFocusPolicy(Qt::NoFocus);
  m_opacity->setToolTip(tr("Fill opacity; region outlines stay visible"));
  // The mask's status goes on a line of its own under the canvas: in the tool
  // row its changing width ("no mask yet" / "unsaved changes" / "mask saved")
  // moved the tools and pushed some into the toolbar's » overflow.
  m_info = new QLabel(this);
  m_info->setObjectName("crayonStatus");

  auto* strip = new QHBoxLayout;
  strip->addWidget(m_toolBar);
  strip->addWidget(new QLabel(tr("Brush"), this));
  strip->addWidget(m_brush);
  strip->addSpacing(12);
  strip->addWidget(new QLabel(tr("Opacity"), this));
  strip->addWidget(m_opacity);
  strip->addStretch(1);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(strip);
  layout->addWidget(m_canvas, 1);
  layout->addWidget(m_info);

  m_recoveryTimer = new QTimer(this);
  m_recoveryTimer->setInterval(kRecoveryIntervalMs);
  connect(m_recoveryTimer, &QTimer::timeout, this, &CrayonPane::writeRecovery);
  m_recoveryTimer->start();

  connect(m_brush, &QSpinBox::valueChanged, m_canvas, &CrayonCanvas::setBrushSize);
  connect(m_canvas, &CrayonCanvas::brushSizeChanged, this, [this](int px) {
    if (m_brush->value() != px) m_brush->setValue(px);
    emit brushSizeChanged(px);
  });
  connect(m_opacity, &QSlider::valueChanged, this, [this](int v) {
    m_canvas->setOverlayOpacity(v / 100.0);
    emit overlayOpacityChanged(v / 100.0);
  });
  connect(m_canvas, &CrayonCanvas::maskEdited, this, [this] {
    m_recoveryWritten = false;
    updateInfo();
  });
  connect(undoStack(), &QUndoStack::cleanChanged, this, [this](bool clean) {
    // Undone back to the saved mask: a recovery copy written meanwhile would
    // offer work the user took back (and a "No" to it discards the others).
    if (clean && m_recoveryOwned) removeRecoveryFile(m_frame);
    updateInfo();
  });
  updateInfo();
}

CrayonPane::~CrayonPane() {
  // The undo stack is the canvas's child and outlives this object's members:
  // its destructor emits cleanChanged(), whose slot must not run on a pane
  // being destroyed (it could remove a recovery copy). Found by UBSan.
  disconnect(undoStack(), nullptr, this, nullptr);
  disconnect(m_canvas, nullptr, this, nullptr);
}

void CrayonPane::setStore(std::optional<AnnotationStore> store, std::optional<AnnotationStore> recovery, QSize frameSize) {
  m_store = std::move(store);
  m_recovery = std::move(recovery);
  m_frameSize = frameSize;
  m_maskSaved = false;
  m_canvas->setFrame({}, {});
  updateInfo();
}

void CrayonPane::setFrame(int frame, const QImage& image) {
  // The same frame again (the window went back to it before another frame
  // arrived): reloading it from disk would drop the unsaved painting.
  if (frame == m_frame && hasUnsavedChanges()) return;
  // Leaving a frame whose save failed: park the work in the recovery copy
  // before the canvas forgets it (the copy may be several seconds old).
  if (frame != m_frame && !saveIfModified()) writeRecovery();
  m_frame = frame;
  m_recoveryOwned = false;
  cv::Mat mask;
  // The one look at the disk for this frame's hand mask; the rest ask m_maskSaved.
  m_maskSaved = m_store && !image.isNull() && std::filesystem::exists(m_store->maskPath(frame));
  if (m_maskSaved) {
    try {
      mask = m_store->readMask(frame, cv::Size(image.width(), image.height()));
    } catch (const std::exception& e) {
      emit saveFailed(QString::fromLocal8Bit(e.what()));
    }
  }
  m_canvas->setFrame(image, mask);
  m_recoveryWritten = false;
  updateInfo();
}

bool CrayonPane::hasUnsavedChanges() const { return !m_canvas->undoStack()->isClean(); }

bool CrayonPane::save() {
  if (!m_store || m_canvas->mask().empty()) return false;
  try {
    m_store->writeMask(m_frame, m_canvas->mask());
  } catch (const std::exception& e) {
    emit saveFailed(QString::fromLocal8Bit(e.what()));
    return false;
  }
  undoStack()->setClean();
  m_maskSaved = true;
  removeRecoveryFile(m_frame);
  emit masksChanged();
  updateInfo();
  return true;
}

void CrayonPane::discardChanges() {
  removeRecoveryFile(m_frame);
  while (undoStack()->canUndo() && !undoStack()->isClean()) undoStack()->undo();
  undoStack()->clear();
  updateInfo();
}

bool CrayonPane::copyPreviousMask() {
  if (!m_store || m_canvas->mask().empty()) return false;
  int previous = -1;
  for (int f : m_store->maskFrames())
    if (f < m_frame) previous = f;
  if (previous < 0) return false;
  try {
    const cv::Mat m = m_store->readMask(previous, cv::Size(m_canvas->mask().cols, m_canvas->mask().rows));
    m_canvas->replaceMask(m, tr("Copy mask of frame %1").arg(previous));
  } catch (const std::exception& e) {
    emit saveFailed(QString::fromLocal8Bit(e.what()));
    return false;
  }
  return true;
}

int CrayonPane::previousMaskFrame() const {
  int previous = -1;
  if (m_store)
    for (int f : m_store->maskFrames())
      if (f < m_frame) previous = f;
  return previous;
}

bool CrayonPane::carryPreviousMask(const std::function<double(int from, int to)>& shiftBetween) {
  if (!m_store || m_canvas->mask().empty()) return false;
  const int previous = previousMaskFrame();
  if (previous < 0) return false;
  try {
    const cv::Size size(m_canvas->mask().cols, m_canvas->mask().rows);
    const cv::Mat m = m_store->readMask(previous, size);
    const int dx = static_cast<int>(std::lround(shiftBetween ? shiftBetween(previous, m_frame) : 0.0));
    const cv::Mat carried = carryMaskSideways(m, dx);  // the one Carry, shared with Propagate
    m_canvas->replaceMask(carried, tr("Carry mask of frame %1 (shifted %2 px)").arg(previous).arg(dx));
  } catch (const std::exception& e) {
    emit saveFailed(QString::fromLocal8Bit(e.what()));
    return false;
  }
  return true;
}

bool CrayonPane::startFrom(const cv::Mat& mask, const QString& what) {
  if (m_canvas->mask().empty() || mask.size() != m_canvas->mask().size() || mask.type() != CV_8UC1) return false;
  m_canvas->replaceMask(mask, what);
  return true;
}

std::vector<int> CrayonPane::recoverableFrames() const { return m_recovery ? m_recovery->maskFrames() : std::vector<int>{}; }

bool CrayonPane::restoreRecovery() {
  if (!m_recovery || m_canvas->mask().empty() || !std::filesystem::exists(m_recovery->maskPath(m_frame))) return false;
  try {
    const cv::Mat m = m_recovery->readMask(m_frame, cv::Size(m_canvas->mask().cols, m_canvas->mask().rows));
    m_canvas->replaceMask(m, tr("Restore unsaved work"));
  } catch (const std::exception& e) {
    emit saveFailed(QString::fromLocal8Bit(e.what()));
    return false;
  }
  return true;
}

void CrayonPane::discardRecovery() {
  for (int f : recoverableFrames()) removeRecoveryFile(f);
}

void CrayonPane::removeRecoveryFile(int frame) {
  if (frame == m_frame) m_recoveryOwned = false;
  if (!m_recovery) return;
  std::error_code ec;
  std::filesystem::remove(m_recovery->maskPath(frame), ec);
}

void CrayonPane::writeRecovery() {
  if (!m_recovery || !hasUnsavedChanges() || m_recoveryWritten || m_canvas->mask().empty()) return;
  try {
    std::filesystem::create_directories(m_recovery->regionsDir());
    m_recovery->writeMask(m_frame, m_canvas->mask(), 1);
    m_recoveryWritten = true;
    m_recoveryOwned = true;
  } catch (const std::exception& e) {
    emit saveFailed(QString::fromLocal8Bit(e.what()));
  }
}

void CrayonPane::setRecoveryInterval(int ms) { m_recoveryTimer->setInterval(ms); }

void CrayonPane::setBrushSize(int px) { m_canvas->setBrushSize(px); }

void CrayonPane::setOverlayOpacity(double opacity) {
  m_opacity->setValue(static_cast<int>(std::lround(opacity * 100)));
}

void CrayonPane::updateInfo() {
  if (!m_store) {
    m_info->setText(tr("Open a drive to paint regions."));
    return;
  }
  m_info->setText(hasUnsavedChanges() ? tr("Frame %1 · unsaved changes").arg(m_frame)
                  : m_maskSaved       ? tr("Frame %1 · mask saved").arg(m_frame)
                                      : tr("Frame %1 · no mask yet").arg(m_frame));
}

}  // namespace digihead
