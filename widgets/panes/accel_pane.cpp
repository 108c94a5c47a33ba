#include "panes/accel_pane.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "views/overlay_colors.h"

namespace digihead {

namespace {
const QColor kBackground(18, 20, 24);
const QColor kGrid(60, 64, 72);
}  // namespace

AccelPane::AccelPane(QWidget* parent) : QWidget(parent) {
  setObjectName("accelPane");
  setFocusPolicy(Qt::NoFocus);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setToolTip(tr("Lateral acceleration around the current frame. Click to go to a frame; wheel to zoom."));
  m_message = tr("No drive open.");
}

void AccelPane::clear(const QString& message) {
  m_frames.clear();
  m_raw.clear();
  m_smooth.clear();
  m_message = message;
  update();
}

void AccelPane::setStream(const AccelStream& stream) {
  m_message = stream.samples().empty() ? tr("This drive has no accelerometer data (accel.csv).") : QString();
  m_frames.clear();
  m_raw.clear();
  m_smooth.clear();
  double peak = 0;
  double sum = 0;
  for (const AccelSample& s : stream.samples()) {
    m_frames.push_back(s.frame);
    m_raw.push_back(s.lateral);
    sum += s.lateral;
    if (m_raw.size() > static_cast<std::size_t>(kSmoothingWindow)) sum -= m_raw[m_raw.size() - 1 - kSmoothingWindow];
    m_smooth.push_back(sum / static_cast<double>(std::min<std::size_t>(m_raw.size(), kSmoothingWindow)));
    peak = std::max(peak, std::abs(s.lateral));
  }
  // A fixed scale for the whole drive, so turns keep their size while scrubbing.
  m_range = std::max(0.5, peak * 1.1);
  update();
}

void AccelPane::setCurrent(int frame) {
  if (frame == m_current) return;
  m_current = frame;
  update();
}

void AccelPane::setHalfWindow(int frames) {
  m_half = std::clamp(frames, 10, 5000);
  update();
}

QRectF AccelPane::plotRect() const { return QRectF(48, 10, std::max(10, width() - 60), std::max(10, height() - 34)); }

std::pair<double, double> AccelPane::shownFrames() const {
  const double span = 2.0 * m_half;
  if (m_frames.empty()) return {m_current - m_half, m_current + m_half};
  // Near either end of the stream the window stays on it and the marker moves
  // off centre, rather than half the plot showing nothing; a stream shorter
  // than the window fills the plot. The current frame is always in view.
  const double lo = std::min<double>(m_frames.front(), m_current), hi = std::max<double>(m_frames.back(), m_current);
  if (hi - lo <= span) return {lo, std::max(hi, lo + 1.0)};
  const double first = std::clamp(static_cast<double>(m_current - m_half), lo, hi - span);
  return {first, first + span};
}

double AccelPane::xOfFrame(double frame) const {
  const QRectF r = plotRect();
  const auto [first, last] = shownFrames();
  return r.left() + (frame - first) * r.width() / (last - first);
}

double AccelPane::yOfValue(double v) const {
  const QRectF r = plotRect();
  return r.center().y() - v / m_range * r.height() / 2.0;
}

void AccelPane::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), kBackground);
  const QRectF r = plotRect();
  const QFontMetrics fm(font());

  // Grid: a line every "nice" number of frames and m/s².
  p.setPen(QPen(kGrid, 1));
  const auto [firstShown, lastShown] = shownFrames();
  const double half = (lastShown - firstShown) / 2;
  const int frameStep = half <= 30 ? 5 : half <= 75 ? 10 : half <= 150 ? 25 : half <= 400 ? 50 : 250;
  for (int f = static_cast<int>(std::floor(firstShown / frameStep)) * frameStep; f <= lastShown; f += frameStep) {
    const double x = xOfFrame(f);
    if (x < r.left() || x > r.right()) continue;
    p.setPen(QPen(kGrid, 1));
    p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    p.setPen(QColor(170, 175, 185));
    const QString label = QString::number(f);
    p.drawText(QPointF(x - fm.horizontalAdvance(label) / 2.0, r.bottom() + fm.ascent() + 4), label);
  }
  const double valueStep = m_range > 8 ? 5 : m_range > 4 ? 2 : m_range > 2 ? 1 : 0.5;
  for (double v = -std::floor(m_range / valueStep) * valueStep; v <= m_range; v += valueStep) {
    const double y = yOfValue(v);
    p.setPen(QPen(kGrid, 1));
    if (std::abs(v) > 1e-9) p.drawLine(QPointF(r.left(), y), QPointF(r.right(), y));
    p.setPen(QColor(170, 175, 185));
    const QString label = QString::number(v, 'g', 3);
    p.drawText(QPointF(r.left() - 6 - fm.horizontalAdvance(label), y + fm.ascent() / 2.0 - 1), label);
  }

  if (m_frames.empty()) {
    // Only the message: a zero line would strike it through, and there is nothing to compare with it.
    p.setPen(QColor(220, 220, 220));
    p.drawText(r, Qt::AlignCenter, m_message);
    return;
  }
  p.setClipRect(r);
  // The zero baseline (thesis Figure 14: white).
  p.setPen(QPen(kBaselineColor, 1.5));
  p.drawLine(QPointF(r.left(), yOfValue(0)), QPointF(r.right(), yOfValue(0)));

  const auto lo = std::lower_bound(m_frames.begin(), m_frames.end(), firstShown - 1) - m_frames.begin();
  const auto hi = std::upper_bound(m_frames.begin(), m_frames.end(), lastShown + 1) - m_frames.begin();
  p.setRenderHint(QPainter::Antialiasing, true);
  // Several samples may share a frame: spread them across it so each is seen.
  auto xOfSample = [&](std::ptrdiff_t i) {
    std::ptrdiff_t first = i, count = 1;
    while (first > 0 && m_frames[static_cast<std::size_t>(first - 1)] == m_frames[static_cast<std::size_t>(i)]) --first;
    while (static_cast<std::size_t>(first + count) < m_frames.size() &&
           m_frames[static_cast<std::size_t>(first + count)] == m_frames[static_cast<std::size_t>(i)])
      ++count;
    return xOfFrame(m_frames[static_cast<std::size_t>(i)] + (i - first + 0.5) / count - 0.5);
  };
  p.setPen(Qt::NoPen);
  p.setBrush(kAccelRawColor);
  for (auto i = lo; i < hi; ++i) p.drawEllipse(QPointF(xOfSample(i), yOfValue(m_raw[static_cast<std::size_t>(i)])), 1.8, 1.8);
  if (hi > lo) {
    QPainterPath path;
    for (auto i = lo; i < hi; ++i) {
      const QPointF q(xOfSample(i), yOfValue(m_smooth[static_cast<std::size_t>(i)]));
      if (i == lo) path.moveTo(q);
      else path.lineTo(q);
    }
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(kAccelSmoothColor, 2));
    p.drawPath(path);
  }
  // The current frame.
  p.setRenderHint(QPainter::Antialiasing, false);
  p.setPen(QPen(kCentreLineColor, 1));
  const double cx = std::round(xOfFrame(m_current));
  p.drawLine(QPointF(cx, r.top()), QPointF(cx, r.bottom()));
  p.setClipping(false);

  p.setPen(QColor(220, 220, 220));
  const QString legend = tr("lateral m/s² · dots raw · line smoothed (%1 samples) · frame %2").arg(kSmoothingWindow).arg(m_current);
  p.drawText(QPointF(r.left() + 6, r.top() + fm.ascent() + 2), legend);
}

void AccelPane::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton) return;
  const QRectF r = plotRect();
  const auto [first, last] = shownFrames();
  const double f = first + (e->position().x() - r.left()) * (last - first) / r.width();
  emit frameRequested(static_cast<int>(std::lround(f)));
}

void AccelPane::wheelEvent(QWheelEvent* e) {
  setHalfWindow(static_cast<int>(m_half * std::pow(1.0015, -e->angleDelta().y())));
  e->accept();
}

}  // namespace digihead
