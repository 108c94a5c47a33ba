#include "frame_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace digihead {

FrameView::FrameView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(160, 120);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void FrameView::setImage(const QImage& image) {
  const bool sizeChanged = image.size() != m_image.size();
  m_image = image;
  if (sizeChanged) resetView();
  update();
}

void FrameView::resetView() {
  m_zoom = 1.0;
  m_pan = {};
  update();
}

double FrameView::scale() const {
  if (m_image.isNull()) return 1.0;
  const double fit = std::min(width() / double(m_image.width()), height() / double(m_image.height()));
  return fit * m_zoom;
}

QPointF FrameView::origin() const {
  const double s = scale();
  return QPointF((width() - m_image.width() * s) / 2.0, (height() - m_image.height() * s) / 2.0) + m_pan;
}

QPointF FrameView::toImage(QPointF p) const {
  const double s = scale();
  return (p - origin()) / s - QPointF(0.5, 0.5);
}

QPointF FrameView::toWidget(QPointF p) const { return (p + QPointF(0.5, 0.5)) * scale() + origin(); }

void FrameView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(32, 32, 32));
  if (m_image.isNull()) return;
  const double s = scale();
  const QRectF target(origin(), QSizeF(m_image.width() * s, m_image.height() * s));
  painter.setRenderHint(QPainter::SmoothPixmapTransform, m_zoom < 2.0);
  painter.drawImage(target, m_image);
}

void FrameView::wheelEvent(QWheelEvent* e) {
  if (!(e->modifiers() & Qt::ControlModifier) || m_image.isNull()) {
    e->ignore();
    return;
  }
  // Zoom about the cursor: keep the image point under it fixed.
  const QPointF cursor = e->position();
  const QPointF before = toImage(cursor);
  m_zoom = std::clamp(m_zoom * std::pow(1.0015, e->angleDelta().y()), 0.25, 32.0);
  m_pan += cursor - toWidget(before);
  update();
  e->accept();
}

void FrameView::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::MiddleButton || (e->button() == Qt::LeftButton && e->modifiers() & Qt::AltModifier)) {
    m_panning = true;
    m_lastPos = e->position();
    e->accept();
    return;
  }
  e->ignore();
}

void FrameView::mouseMoveEvent(QMouseEvent* e) {
  if (!m_panning) {
    e->ignore();
    return;
  }
  m_pan += e->position() - m_lastPos;
  m_lastPos = e->position();
  update();
}

void FrameView::mouseReleaseEvent(QMouseEvent* e) {
  if (m_panning) m_panning = false;
  else e->ignore();
}

}  // namespace digihead
