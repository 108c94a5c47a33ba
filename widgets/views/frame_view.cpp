#include "views/frame_view.h"

#include <QMouseEvent>
#include <QPaintEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace digihead {

FrameView::FrameView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(160, 90);  // the Grids pane stacks two: they must fit a 700 px window with the accelerometer open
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

QTransform FrameView::imageTransform() const {
  const double s = scale();
  const QPointF o = origin();
  return QTransform(s, 0, 0, s, o.x() + 0.5 * s, o.y() + 0.5 * s);
}

QRect FrameView::widgetRectOf(const QRect& r, int margin) const {
  const QRectF image(r.x() - 0.5, r.y() - 0.5, r.width(), r.height());
  return imageTransform().mapRect(image).toAlignedRect().adjusted(-margin, -margin, margin, margin);
}

void FrameView::updateImageRect(const QRect& imageRect, int margin) {
  if (!imageRect.isEmpty()) update(widgetRectOf(imageRect, margin));
}

void FrameView::paintOverlay(QPainter&, const QRect&) {}

void FrameView::paintEvent(QPaintEvent* e) {
  m_lastPaintRect = e->rect();
  QPainter painter(this);
  painter.fillRect(e->rect(), QColor(32, 32, 32));
  if (m_image.isNull()) return;
  // Only the image pixels under the exposed rectangle are drawn.
  const QTransform t = imageTransform();
  const QRectF exposedF = t.inverted().mapRect(QRectF(e->rect())).translated(0.5, 0.5);
  const QRect exposed = exposedF.toAlignedRect().adjusted(-1, -1, 1, 1).intersected(m_image.rect());
  if (exposed.isEmpty()) return;
  painter.setTransform(t);
  // Smooth when shrinking; show crisp pixels when magnified (annotators need to see edges).
  painter.setRenderHint(QPainter::SmoothPixmapTransform, scale() < 1.0);
  painter.drawImage(QRectF(exposed).translated(-0.5, -0.5), m_image, exposed);
  painter.setRenderHint(QPainter::Antialiasing, true);
  paintOverlay(painter, exposed);
}

void FrameView::wheelEvent(QWheelEvent* e) {
  if (m_image.isNull()) {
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
