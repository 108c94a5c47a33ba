#include "views/timeline_widget.h"

#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "views/overlay_colors.h"

namespace digihead {

TimelineWidget::TimelineWidget(QWidget* parent) : QWidget(parent) {
  setFocusPolicy(Qt::NoFocus);
  setMinimumHeight(46);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  setToolTip(tr("Click or drag to go to a frame. Aqua ticks: movement dots; orange ticks: region masks."));
}

void TimelineWidget::setRange(int first, int last) {
  m_first = first;
  m_last = last;
  m_current = std::clamp(m_current, first, std::max(first, last));
  update();
}

void TimelineWidget::setCurrent(int frame) {
  if (frame == m_current) return;
  m_current = frame;
  update();
}

void TimelineWidget::setMovementMarks(std::set<int> frames) {
  m_movement = std::move(frames);
  update();
}

void TimelineWidget::setRegionMarks(std::set<int> frames) {
  m_regions = std::move(frames);
  update();
}

void TimelineWidget::setDetectedClasses(std::map<int, MovementClass> classes, int bands) {
  m_classes = std::move(classes);
  m_bands = std::max(1, bands);
  update();
}

QRectF TimelineWidget::track() const { return QRectF(8, 4, std::max(1, width() - 16), height() - 8); }

double TimelineWidget::xOf(int frame) const {
  const QRectF t = track();
  const int n = std::max(1, m_last - m_first + 1);
  return t.left() + (frame - m_first + 0.5) * t.width() / n;
}

int TimelineWidget::frameAt(double x) const {
  const QRectF t = track();
  const int n = std::max(1, m_last - m_first + 1);
  const int f = m_first + static_cast<int>(std::floor((x - t.left()) * n / t.width()));
  return std::clamp(f, m_first, std::max(m_first, m_last));
}

void TimelineWidget::setDoubt(std::map<int, double> doubt) {
  m_doubt = std::move(doubt);
  m_doubtMin = m_doubtMax = 0;
  if (!m_doubt.empty()) {
    const auto [lo, hi] = std::minmax_element(m_doubt.begin(), m_doubt.end(),
                                              [](const auto& a, const auto& b) { return a.second < b.second; });
    m_doubtMin = lo->second;
    m_doubtMax = hi->second;
  }
  update();
}

double TimelineWidget::doubtBrightness(double doubt) const {
  if (!(m_doubtMax > m_doubtMin)) return 1;  // one level of doubt: all equally worth a look
  const double r = std::clamp((doubt - m_doubtMin) / (m_doubtMax - m_doubtMin), 0.0, 1.0);
  return kMinDoubtBrightness + (1 - kMinDoubtBrightness) * r;
}

void TimelineWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  const QRectF t = track();
  p.fillRect(t, QColor(40, 42, 46));
  if (m_last < m_first) return;
  const double rowH = t.height() / (m_doubt.empty() ? 3.0 : 4.0);
  // Row 1: movement dots; row 2: detected classes; row 3: region masks; row 4 (after Annotate Drive): doubt.
  const int n = m_last - m_first + 1;
  const double w = std::max(1.0, t.width() / n);
  for (const auto& [frame, cls] : m_classes) {
    if (frame < m_first || frame > m_last) continue;
    p.fillRect(QRectF(xOf(frame) - w / 2, t.top() + rowH, w, rowH), movementClassColor(cls, m_bands));
  }
  for (const auto& [frame, d] : m_doubt) {
    if (frame < m_first || frame > m_last) continue;
    const double k = doubtBrightness(d);
    p.fillRect(QRectF(xOf(frame) - w / 2, t.top() + 3 * rowH, w, rowH),
               QColor::fromRgbF(kDoubtColor.redF() * k, kDoubtColor.greenF() * k, kDoubtColor.blueF() * k));
  }
  auto ticks = [&](const std::set<int>& frames, double top, QColor c) {
    for (int f : frames) {
      if (f < m_first || f > m_last) continue;
      p.fillRect(QRectF(std::round(xOf(f)) - 1, top, 2, rowH), c);
    }
  };
  ticks(m_movement, t.top(), kDotColor);
  ticks(m_regions, t.top() + 2 * rowH, kRegionMarkColor);
  // Handle of the current frame.
  const double x = xOf(m_current);
  p.setPen(QPen(Qt::white, 2));
  p.drawLine(QPointF(x, t.top() - 3), QPointF(x, t.bottom() + 3));
}

void TimelineWidget::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || m_last < m_first) return;
  emit frameRequested(frameAt(e->position().x()));
}

void TimelineWidget::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & Qt::LeftButton) || m_last < m_first) return;
  emit frameRequested(frameAt(e->position().x()));
}

}  // namespace digihead
