#include "views/movement_frame_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "common/image_geometry.h"
#include "views/overlay_colors.h"

namespace digihead {

MovementFrameView::MovementFrameView(bool interactive, QWidget* parent) : FrameView(parent), m_interactive(interactive) {
  if (interactive) setCursor(Qt::CrossCursor);
}

void MovementFrameView::setDot(std::optional<QPointF> dot) {
  m_dot = dot;
  update();
}

void MovementFrameView::setSuggestion(std::optional<MovementSuggestion> s) {
  m_suggestion = std::move(s);
  update();
}

void MovementFrameView::setShowSuggestion(bool on) {
  m_showSuggestion = on;
  update();
}

void MovementFrameView::setBands(const MovementClassifier* classifier) {
  m_bands = classifier;
  update();
}

void MovementFrameView::setCaption(const QString& text) {
  m_caption = text;
  update();
}

QPointF MovementFrameView::imagePointOf(const QPointF& widgetPos) const {
  // A mouse position names the widget pixel under the cursor; aim at its centre.
  const QPointF p = toImage(widgetPos + QPointF(0.5, 0.5));
  const QSize s = image().size();
  return {std::clamp(p.x(), 0.0, s.width() - 1.0), std::clamp(p.y(), 0.0, s.height() - 1.0)};
}

void MovementFrameView::paintEvent(QPaintEvent* e) {
  FrameView::paintEvent(e);
  if (m_caption.isEmpty()) return;
  QPainter p(this);
  QFont f = font();
  f.setBold(true);
  p.setFont(f);
  const QRect box = p.fontMetrics().boundingRect(m_caption).adjusted(-6, -3, 6, 3).translated(10, 10 + p.fontMetrics().ascent());
  p.fillRect(box, QColor(0, 0, 0, 160));
  p.setPen(Qt::white);
  p.drawText(box, Qt::AlignCenter, m_caption);
}

void MovementFrameView::paintOverlay(QPainter& p, const QRect&) {
  const QSize size = image().size();
  const cv::Point2d c = imageCentre(cv::Size(size.width(), size.height()));
  const QTransform t = imageTransform();
  p.save();
  p.resetTransform();
  auto toW = [&](QPointF q) { return t.map(q); };
  const double top = toW(QPointF(0, -0.5)).y();
  const double bottom = toW(QPointF(0, size.height() - 0.5)).y();

  if (m_bands) {
    const MovementClassifier::Options& o = m_bands->options();
    const double k = size.width() / o.referenceWidth;
    QFont f = font();
    f.setPointSizeF(std::max(6.0, f.pointSizeF() * 0.8));
    p.setFont(f);
    const QFontMetrics fm(f);
    // Edges of the bands; label each band by the class a dot inside it gets.
    std::vector<double> edges;
    for (int i = 0; i < o.bandsPerSide; ++i) edges.push_back((o.centreWidth / 2 + i * o.sideWidth) * k);
    const double sidePx = o.sideWidth * k * t.m11();
    const bool labelsFit = fm.horizontalAdvance(QString("L%1").arg(o.bandsPerSide)) + 4 <= sidePx;
    for (int side : {-1, 1}) {
      for (std::size_t i = 0; i < edges.size(); ++i) {
        const double x = toW(QPointF(c.x + side * edges[i], 0)).x();
        p.setPen(QPen(QColor(255, 255, 255, i == 0 ? 170 : 90), 1));
        p.drawLine(QPointF(x, top), QPointF(x, bottom));
        const double inner = edges[i];
        const double outer = i + 1 < edges.size() ? edges[i + 1] : inner + o.sideWidth * k;
        const double mid = toW(QPointF(c.x + side * (inner + outer) / 2, 0)).x();
        const QString name = (side < 0 ? "L" : "R") + QString::number(i + 1);
        // Labels only when every band has room for one; crowded labels help nobody.
        if (labelsFit) {
          p.setPen(QColor(255, 255, 255, 200));
          p.drawText(QPointF(mid - fm.horizontalAdvance(name) / 2.0, bottom - 4), name);
        }
      }
    }
    if (labelsFit) {
      p.setPen(QColor(255, 255, 255, 200));
      p.drawText(QPointF(toW(QPointF(c.x, 0)).x() - fm.horizontalAdvance("C") / 2.0, bottom - 4), "C");
    }
  }

  // The vertical centre line (thesis Figure 13).
  const double cx = toW(QPointF(c.x, 0)).x();
  p.setPen(QPen(kCentreLineColor, 2));
  p.drawLine(QPointF(cx, top), QPointF(cx, bottom));

  if (m_suggestion && m_showSuggestion) {
    for (const PointVector& v : m_suggestion->vectors) {
      const QColor col = v.inlier ? kInlierColor : kOutlierColor;
      p.setPen(QPen(col, 1.5));
      p.drawLine(toW(v.from), toW(v.to));
      p.setBrush(col);
      p.drawEllipse(toW(v.to), 2.0, 2.0);
    }
    const MovementEstimate& e = m_suggestion->estimate;
    if (e.valid()) {
      const double sy = e.shiftY == e.shiftY ? e.shiftY : 0.0;
      const QPointF s = toW(QPointF(c.x + e.shiftX, c.y + sy));
      p.setBrush(Qt::NoBrush);
      p.setPen(QPen(kSuggestionColor, 2.5));
      p.drawEllipse(s, 8.0, 8.0);
      p.drawLine(s + QPointF(-12, 0), s + QPointF(-5, 0));
      p.drawLine(s + QPointF(5, 0), s + QPointF(12, 0));
    }
  }

  if (const auto d = dot()) {
    const QPointF w = toW(*d);
    // The vector the dot stands for: from the centre line to the dot (Figure 12).
    p.setPen(QPen(kDotColor, 1.5, Qt::DashLine));
    p.drawLine(QPointF(cx, w.y()), w);
    p.setPen(QPen(Qt::black, 1.5));
    p.setBrush(kDotColor);
    p.drawEllipse(w, 6.0, 6.0);
  }
  p.restore();
}

void MovementFrameView::mousePressEvent(QMouseEvent* e) {
  if (!m_interactive || image().isNull() || e->button() != Qt::LeftButton || (e->modifiers() & Qt::AltModifier)) {
    FrameView::mousePressEvent(e);
    return;
  }
  m_dragging = true;
  m_dragDot = imagePointOf(e->position());
  update();
  e->accept();
}

void MovementFrameView::mouseMoveEvent(QMouseEvent* e) {
  if (!m_dragging) {
    FrameView::mouseMoveEvent(e);
    return;
  }
  m_dragDot = imagePointOf(e->position());
  update();
}

void MovementFrameView::mouseReleaseEvent(QMouseEvent* e) {
  if (!m_dragging || e->button() != Qt::LeftButton) {
    FrameView::mouseReleaseEvent(e);
    return;
  }
  m_dragDot = imagePointOf(e->position());
  m_dragging = false;
  const QPointF placed = *m_dragDot;
  m_dragDot.reset();
  m_dot = placed;
  update();
  emit dotEdited(placed);
}

}  // namespace digihead
