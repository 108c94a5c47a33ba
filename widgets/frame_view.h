#pragma once

#include <QImage>
#include <QWidget>

namespace digihead {

/// Shows one frame scaled to fit, aspect preserved, with zoom (Ctrl+wheel)
/// and pan (drag) on top of the fitted view.
class FrameView : public QWidget {
  Q_OBJECT
 public:
  explicit FrameView(QWidget* parent = nullptr);

  void setImage(const QImage& image);
  const QImage& image() const { return m_image; }
  void resetView();
  double zoom() const { return m_zoom; }

  /// Widget position → image pixel coordinates (pixel centres on integers).
  QPointF toImage(QPointF widgetPos) const;
  QPointF toWidget(QPointF imagePos) const;

  QSize sizeHint() const override { return {640, 480}; }

 protected:
  void paintEvent(QPaintEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;

 private:
  /// Scale and offset that map image pixels to widget pixels.
  double scale() const;
  QPointF origin() const;

  QImage m_image;
  double m_zoom = 1.0;
  QPointF m_pan;  // widget pixels
  bool m_panning = false;
  QPointF m_lastPos;
};

}  // namespace digihead
