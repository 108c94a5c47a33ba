#pragma once

#include <QImage>
#include <QWidget>

namespace digihead {

/// Shows one frame scaled to fit, aspect preserved, with zoom (wheel, about
/// the cursor) and pan (middle-drag or Alt+drag) on top of the fitted view.
/// Subclasses draw overlays in image coordinates through paintOverlay() and
/// repaint only what changed through updateImageRect(); paintEvent() draws
/// only the exposed part of the image (Qt's scribble example).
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

  /// Painter transform from image coordinates (pixel centres on integers) to widget pixels.
  QTransform imageTransform() const;
  /// The widget rectangle covering image rectangle `r` (pixel indices), plus `margin` widget px.
  QRect widgetRectOf(const QRect& r, int margin = 1) const;
  /// Widget rectangle of the last paint event (tests check that strokes repaint only what changed).
  QRect lastPaintRect() const { return m_lastPaintRect; }
  bool isPanning() const { return m_panning; }

 protected:
  /// Draws on top of the image. `p` already maps image coordinates; `exposed`
  /// is the part of the image (pixel indices) being repainted.
  virtual void paintOverlay(QPainter& p, const QRect& exposed);
  void updateImageRect(const QRect& imageRect, int margin = 1);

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
  QRect m_lastPaintRect;
};

}  // namespace digihead
