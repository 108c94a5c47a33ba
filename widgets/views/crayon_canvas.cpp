#include "views/crayon_canvas.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "commands/mask_stroke_command.h"
#include "views/overlay_colors.h"

namespace digihead {

namespace {

QRect toQRect(const cv::Rect& r) { return QRect(r.x, r.y, r.width, r.height); }
cv::Rect toCvRect(const QRect& r) { return cv::Rect(r.x(), r.y(), r.width(), r.height()); }

QRgb premultiplied(const QColor& c, int alpha) {
  return qRgba(c.red() * alpha / 255, c.green() * alpha / 255, c.blue() * alpha / 255, alpha);
}

}  // namespace

CrayonCanvas::CrayonCanvas(QWidget* parent) : FrameView(parent) {
  m_undo = new QUndoStack(this);
  setMouseTracking(true);
  setCursor(Qt::BlankCursor);
}

void CrayonCanvas::setFrame(const QImage& frame, const cv::Mat& mask) {
  m_stroking = false;
  m_undo->clear();
  if (frame.isNull()) m_mask = cv::Mat();
  else if (mask.empty()) m_mask = cv::Mat::zeros(frame.height(), frame.width(), CV_8UC1);
  else m_mask = mask.clone();
  m_overlay = frame.isNull() ? QImage() : QImage(frame.size(), QImage::Format_ARGB32_Premultiplied);
  m_prediction = cv::Mat();
  m_predictionImage = QImage();
  m_autoImage = QImage();
  setImage(frame);
  refreshOverlay(m_overlay.rect());
  update();
}

void CrayonCanvas::setBrushSize(int px) {
  px = std::clamp(px, 1, 200);
  if (px == m_brush) return;
  if (m_cursor) update(cursorRect(*m_cursor));
  m_brush = px;
  if (m_cursor) update(cursorRect(*m_cursor));
  emit brushSizeChanged(px);
}

void CrayonCanvas::setOverlayOpacity(double opacity) {
  opacity = std::clamp(opacity, 0.0, 1.0);
  if (opacity == m_opacity) return;
  m_opacity = opacity;
  refreshOverlay(m_overlay.rect());
  update();
}

void CrayonCanvas::setOverlayVisible(bool on) {
  m_overlayVisible = on;
  update();
}

QPointF CrayonCanvas::imagePointOf(const QPointF& widgetPos) const {
  return toImage(widgetPos + QPointF(0.5, 0.5));
}

QRect CrayonCanvas::paintSegment(QPointF a, QPointF b) {
  if (m_mask.empty()) return {};
  // A pixel is painted iff its centre lies within r of the segment: a hard
  // disc swept from a to b, the same footprint at any mouse speed.
  const double r = m_brush / 2.0;
  const double r2 = r * r + 1e-9;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - r)));
  const int x1 = std::min(m_mask.cols - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - r)));
  const int y1 = std::min(m_mask.rows - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + r)));
  if (x0 > x1 || y0 > y1) return {};
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double len2 = dx * dx + dy * dy;
  const auto value = static_cast<uchar>(m_label);
  int minX = INT32_MAX, minY = INT32_MAX, maxX = -1, maxY = -1;
  for (int y = y0; y <= y1; ++y) {
    uchar* row = m_mask.ptr<uchar>(y);
    for (int x = x0; x <= x1; ++x) {
      double t = len2 > 0 ? ((x - a.x()) * dx + (y - a.y()) * dy) / len2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double ex = a.x() + t * dx - x, ey = a.y() + t * dy - y;
      if (ex * ex + ey * ey > r2) continue;
      row[x] = value;
      minX = std::min(minX, x);
      maxX = std::max(maxX, x);
      minY = std::min(minY, y);
      maxY = std::max(maxY, y);
    }
  }
  if (maxX < 0) return {};
  const QRect dirty(QPoint(minX, minY), QPoint(maxX, maxY));
  refreshOverlay(dirty);
  updateImageRect(dirty.adjusted(-1, -1, 1, 1), 2);
  return dirty;
}

void CrayonCanvas::refreshOverlay(const QRect& imageRect) {
  if (m_overlay.isNull()) return;
  // Outlines depend on neighbours, so one pixel around the change is redone too.
  const QRect r = imageRect.adjusted(-1, -1, 1, 1).intersected(m_overlay.rect());
  const int fillAlpha = static_cast<int>(std::lround(m_opacity * 255));
  const QRgb fill[3] = {0, premultiplied(kSafeColor, fillAlpha), premultiplied(kUnsafeColor, fillAlpha)};
  const QRgb edge[3] = {0, premultiplied(kSafeColor, 255), premultiplied(kUnsafeColor, 255)};
  const int w = m_mask.cols, h = m_mask.rows;
  for (int y = r.top(); y <= r.bottom(); ++y) {
    const uchar* row = m_mask.ptr<uchar>(y);
    const uchar* up = y > 0 ? m_mask.ptr<uchar>(y - 1) : row;
    const uchar* down = y + 1 < h ? m_mask.ptr<uchar>(y + 1) : row;
    auto* out = reinterpret_cast<QRgb*>(m_overlay.scanLine(y));
    for (int x = r.left(); x <= r.right(); ++x) {
      const uchar l = row[x];
      if (l == 0 || l > 2) {
        out[x] = 0;
        continue;
      }
      const bool outline = up[x] != l || down[x] != l || (x > 0 && row[x - 1] != l) || (x + 1 < w && row[x + 1] != l);
      out[x] = outline ? edge[l] : fill[l];
    }
  }
}

QRect CrayonCanvas::cursorRect(QPointF p) const {
  const double s = imageTransform().m11();
  const QPointF w = imageTransform().map(p);
  const double rad = m_brush / 2.0 * s + 3;
  return QRectF(w.x() - rad, w.y() - rad, 2 * rad, 2 * rad).toAlignedRect().adjusted(-1, -1, 1, 1);
}

void CrayonCanvas::moveCursorMark(std::optional<QPointF> p) {
  if (m_cursor) update(cursorRect(*m_cursor));
  m_cursor = p;
  if (m_cursor) update(cursorRect(*m_cursor));
}

void CrayonCanvas::setPrediction(const cv::Mat& labels) {
  if (labels.empty() || m_mask.empty() || labels.size() != m_mask.size() || labels.type() != CV_8UC1) {
    m_prediction = cv::Mat();
    m_predictionImage = QImage();
    update();
    return;
  }
  m_prediction = labels.clone();
  // Faint and unoutlined, so it reads as a proposal beside the painted regions.
  m_predictionImage = QImage(labels.cols, labels.rows, QImage::Format_ARGB32_Premultiplied);
  const auto faint = [](const QColor& c) { return qPremultiply(qRgba(c.red(), c.green(), c.blue(), 90)); };
  const QRgb safe = faint(kSafeColor), unsafe = faint(kUnsafeColor);
  for (int y = 0; y < labels.rows; ++y) {
    const uchar* l = labels.ptr<uchar>(y);
    auto* out = reinterpret_cast<QRgb*>(m_predictionImage.scanLine(y));
    for (int x = 0; x < labels.cols; ++x) out[x] = l[x] == kSafe ? safe : l[x] == kUnsafe ? unsafe : 0;
  }
  update();
}

QImage autoLayerImage(const cv::Mat& labels, const cv::Mat& confidence) {
  if (labels.empty() || labels.type() != CV_8UC1 ||
      (!confidence.empty() && (confidence.size() != labels.size() || confidence.type() != CV_8UC1)))
    return {};
  // One colour per confidence byte and label: a table, not a division and a
  // rounding per pixel.
  std::array<QRgb, 256> safe{}, unsafe{};
  for (int c = 0; c < 256; ++c) {
    const int alpha = static_cast<int>(std::lround(30 + 110 * std::abs(2.0 * c / 255.0 - 1.0)));
    safe[static_cast<std::size_t>(c)] = qPremultiply(qRgba(kAutoSafeColor.red(), kAutoSafeColor.green(), kAutoSafeColor.blue(), alpha));
    unsafe[static_cast<std::size_t>(c)] =
        qPremultiply(qRgba(kAutoUnsafeColor.red(), kAutoUnsafeColor.green(), kAutoUnsafeColor.blue(), alpha));
  }
  QImage image(labels.cols, labels.rows, QImage::Format_ARGB32_Premultiplied);
  for (int y = 0; y < labels.rows; ++y) {
    const uchar* l = labels.ptr<uchar>(y);
    const uchar* c = confidence.empty() ? nullptr : confidence.ptr<uchar>(y);
    auto* out = reinterpret_cast<QRgb*>(image.scanLine(y));
    for (int x = 0; x < labels.cols; ++x) {
      const std::size_t sure = c ? c[x] : 255;
      out[x] = l[x] == kSafe ? safe[sure] : l[x] == kUnsafe ? unsafe[sure] : 0;
    }
  }
  return image;
}

void CrayonCanvas::setAutoLayer(const cv::Mat& labels, const cv::Mat& confidence) {
  setAutoLayerImage(autoLayerImage(labels, confidence));
}

void CrayonCanvas::setAutoLayerImage(QImage image) {
  if (image.isNull() || m_mask.empty() || image.width() != m_mask.cols || image.height() != m_mask.rows) {
    if (!m_autoImage.isNull()) update();
    m_autoImage = QImage();
    return;
  }
  m_autoImage = std::move(image);
  update();
}

bool CrayonCanvas::acceptPrediction(const QString& text) {
  if (m_prediction.empty() || m_mask.empty()) return false;
  cv::Mat merged = m_mask.clone();
  m_prediction.copyTo(merged, m_mask == kUnannotated);
  replaceMask(merged, text);
  return true;
}

void CrayonCanvas::paintOverlay(QPainter& p, const QRect& exposed) {
  if (m_overlayVisible && !m_autoImage.isNull()) {
    p.setRenderHint(QPainter::SmoothPixmapTransform, imageTransform().m11() < 1.0);
    p.drawImage(QRectF(exposed).translated(-0.5, -0.5), m_autoImage, exposed);
  }
  if (m_overlayVisible && !m_predictionImage.isNull()) {
    p.setRenderHint(QPainter::SmoothPixmapTransform, imageTransform().m11() < 1.0);
    p.drawImage(QRectF(exposed).translated(-0.5, -0.5), m_predictionImage, exposed);
  }
  if (m_overlayVisible && !m_overlay.isNull()) {
    p.setRenderHint(QPainter::SmoothPixmapTransform, imageTransform().m11() < 1.0);
    p.drawImage(QRectF(exposed).translated(-0.5, -0.5), m_overlay, exposed);
  }
  if (m_cursor && !isPanning()) {
    const QColor c = m_label == kSafe ? kSafeColor : m_label == kUnsafe ? kUnsafeColor : QColor(Qt::white);
    const double rad = m_brush / 2.0 * imageTransform().m11();
    const QPointF w = imageTransform().map(*m_cursor);
    p.save();
    p.resetTransform();
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(QColor(0, 0, 0, 180), 3));
    p.drawEllipse(w, rad, rad);
    p.setPen(QPen(c, 1.5, m_label == kUnannotated ? Qt::DashLine : Qt::SolidLine));
    p.drawEllipse(w, rad, rad);
    p.restore();
  }
}

void CrayonCanvas::mousePressEvent(QMouseEvent* e) {
  if (m_mask.empty() || e->button() != Qt::LeftButton || (e->modifiers() & Qt::AltModifier)) {
    FrameView::mousePressEvent(e);
    return;
  }
  m_stroking = true;
  m_strokeBefore = m_mask.clone();
  const QPointF p = imagePointOf(e->position());
  m_strokePoints = {p};
  m_strokeRect = paintSegment(p, p);
  moveCursorMark(p);
  e->accept();
}

void CrayonCanvas::mouseMoveEvent(QMouseEvent* e) {
  const QPointF p = imagePointOf(e->position());
  if (!m_stroking) {
    FrameView::mouseMoveEvent(e);
    moveCursorMark(p);
    return;
  }
  // Interpolate: sweep the brush along the whole segment since the last event.
  m_strokeRect |= paintSegment(m_strokePoints.back(), p);
  m_strokePoints.push_back(p);
  moveCursorMark(p);
}

void CrayonCanvas::mouseReleaseEvent(QMouseEvent* e) {
  if (!m_stroking || e->button() != Qt::LeftButton) {
    FrameView::mouseReleaseEvent(e);
    return;
  }
  const QPointF p = imagePointOf(e->position());
  m_strokeRect |= paintSegment(m_strokePoints.back(), p);
  m_strokePoints.push_back(p);
  finishStroke();
}

void CrayonCanvas::finishStroke() {
  m_stroking = false;
  if (m_fill && m_strokePoints.size() >= 3) {
    std::vector<cv::Point> poly;
    poly.reserve(m_strokePoints.size());
    for (const QPointF& q : m_strokePoints) poly.emplace_back(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
    // 8-connected, no anti-aliasing: the fill writes the label value exactly.
    cv::fillPoly(m_mask, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(m_label), cv::LINE_8);
    const QRect filled = toQRect(cv::boundingRect(poly) & cv::Rect(0, 0, m_mask.cols, m_mask.rows));
    refreshOverlay(filled);
    updateImageRect(filled.adjusted(-1, -1, 1, 1), 2);
    m_strokeRect |= filled;
  }
  m_strokePoints.clear();
  const QRect rect = m_strokeRect.intersected(QRect(0, 0, m_mask.cols, m_mask.rows));
  if (rect.isEmpty()) return;
  const cv::Rect cr = toCvRect(rect);
  cv::Mat before = m_strokeBefore(cr).clone();
  cv::Mat after = m_mask(cr).clone();
  m_strokeBefore.release();
  const QString text = m_label == kUnannotated ? tr("Erase") : m_fill ? tr("Fill region") : tr("Paint stroke");
  m_undo->push(new MaskStrokeCommand([this](const QRect& r, const cv::Mat& px) { applyPatch(r, px); }, rect,
                                     std::move(before), std::move(after), text));
  emit maskEdited();
}

void CrayonCanvas::replaceMask(const cv::Mat& mask, const QString& text) {
  if (m_mask.empty() || mask.size() != m_mask.size() || mask.type() != CV_8UC1) return;
  cv::Mat before = m_mask.clone();
  mask.copyTo(m_mask);
  refreshOverlay(m_overlay.rect());
  update();
  m_undo->push(new MaskStrokeCommand([this](const QRect& r, const cv::Mat& px) { applyPatch(r, px); },
                                     QRect(0, 0, m_mask.cols, m_mask.rows), std::move(before), m_mask.clone(), text));
  emit maskEdited();
}

void CrayonCanvas::applyPatch(const QRect& rect, const cv::Mat& pixels) {
  if (m_mask.empty()) return;
  pixels.copyTo(m_mask(toCvRect(rect)));
  refreshOverlay(rect);
  updateImageRect(rect.adjusted(-1, -1, 1, 1), 2);
  emit maskEdited();
}

void CrayonCanvas::wheelEvent(QWheelEvent* e) {
  if (e->modifiers() & Qt::ControlModifier) {
    const int steps = e->angleDelta().y() / 120;
    const int unit = std::max(1, m_brush / 8);
    setBrushSize(m_brush + (steps != 0 ? steps : (e->angleDelta().y() > 0 ? 1 : -1)) * unit);
    e->accept();
    return;
  }
  FrameView::wheelEvent(e);
  if (m_cursor) moveCursorMark(imagePointOf(e->position()));
}

void CrayonCanvas::leaveEvent(QEvent* e) {
  moveCursorMark(std::nullopt);
  FrameView::leaveEvent(e);
}

}  // namespace digihead
