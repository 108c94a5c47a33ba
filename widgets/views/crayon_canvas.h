#pragma once

#include <QUndoStack>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "drive/annotation_store.h"
#include "views/frame_view.h"

namespace digihead {

/// The crayon canvas (thesis Figures 3, 35): paints a region mask over a
/// frame. The mask is the truth — CV_8UC1, every pixel exactly 0
/// (unannotated), 1 (safe) or 2 (unsafe); strokes are hard-edged discs swept
/// along the segment between consecutive mouse positions, so fast strokes
/// leave no holes and the eraser writes 0. The overlay (a translucent fill
/// with opaque region outlines) is recomputed and repainted only inside each
/// change's dirty rectangle. Each stroke is one MaskStrokeCommand on the undo
/// stack, holding only the dirty rectangle's before/after pixels.
class CrayonCanvas : public FrameView {
  Q_OBJECT
 public:
  explicit CrayonCanvas(QWidget* parent = nullptr);

  /// Shows `frame` with `mask` (empty = all unannotated). Clears the undo stack.
  void setFrame(const QImage& frame, const cv::Mat& mask);
  const cv::Mat& mask() const { return m_mask; }
  QUndoStack* undoStack() const { return m_undo; }

  /// The label strokes write: kSafe, kUnsafe or kUnannotated (eraser).
  void setLabel(RegionLabel l) { m_label = l; }
  RegionLabel label() const { return m_label; }
  /// Brush diameter in frame pixels.
  void setBrushSize(int px);
  int brushSize() const { return m_brush; }
  /// When on, a stroke is closed on release and its inside filled with the label.
  void setFillClosedStrokes(bool on) { m_fill = on; }
  bool fillClosedStrokes() const { return m_fill; }
  /// Opacity of the fill (0 … 1); outlines stay opaque.
  void setOverlayOpacity(double opacity);
  double overlayOpacity() const { return m_opacity; }
  void setOverlayVisible(bool on);
  bool overlayVisible() const { return m_overlayVisible; }

  /// A classifier's proposal for this frame (CV_8UC1 RegionLabel, frame size;
  /// empty clears it), drawn faintly under the painting — proposals are
  /// never mask pixels until accepted. Cleared by setFrame().
  void setPrediction(const cv::Mat& labels);
  const cv::Mat& prediction() const { return m_prediction; }
  /// Takes the prediction into the mask where nothing is painted (painted
  /// pixels are the user's and stay) as one undo step; false if there is none.
  bool acceptPrediction(const QString& text);

  /// The frame's auto-annotation (issue 25) drawn under everything else:
  /// `labels` CV_8UC1 RegionLabel and `confidence` CV_8UC1 (255 = safe) of
  /// the frame size; safe teal, unsafe amber, each as opaque as it is sure
  /// (alpha 30 + 110 · |2P − 1|, so the frame shows through), unsure pixels clear — unlike the hand
  /// mask's blue and red. Empty clears it; cleared by setFrame().
  void setAutoLayer(const cv::Mat& labels, const cv::Mat& confidence);
  /// The same layer made by autoLayerImage() (off the GUI thread); a null
  /// image, or one not of the mask's size, clears it.
  void setAutoLayerImage(QImage image);
  bool hasAutoLayer() const { return !m_autoImage.isNull(); }
  /// The layer's colour at a frame pixel (tests, grabs).
  QRgb autoLayerPixel(int x, int y) const { return m_autoImage.pixel(x, y); }

  /// Replaces the whole mask as one undoable action (copy previous, recovery).
  void replaceMask(const cv::Mat& mask, const QString& text);

  /// Paints a segment from `a` to `b` (image coordinates) with the current
  /// brush and label, without an undo step (strokes use it between press and release).
  QRect paintSegment(QPointF a, QPointF b);

 signals:
  void maskEdited();
  void brushSizeChanged(int px);

 protected:
  void paintOverlay(QPainter& p, const QRect& exposed) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void leaveEvent(QEvent* e) override;

 private:
  QPointF imagePointOf(const QPointF& widgetPos) const;
  void applyPatch(const QRect& rect, const cv::Mat& pixels);
  void refreshOverlay(const QRect& imageRect);
  void finishStroke();
  void moveCursorMark(std::optional<QPointF> p);
  QRect cursorRect(QPointF p) const;

  cv::Mat m_mask;
  QImage m_overlay;  // ARGB32 premultiplied, frame-sized
  cv::Mat m_prediction;
  QImage m_predictionImage;  // ARGB32 premultiplied, faint
  QImage m_autoImage;        // ARGB32 premultiplied: the auto layer
  QUndoStack* m_undo;
  RegionLabel m_label = kSafe;
  int m_brush = 24;
  bool m_fill = false;
  double m_opacity = 0.45;
  bool m_overlayVisible = true;

  bool m_stroking = false;
  cv::Mat m_strokeBefore;
  QRect m_strokeRect;
  std::vector<QPointF> m_strokePoints;
  std::optional<QPointF> m_cursor;
};

/// The auto layer's picture (CrayonCanvas::setAutoLayer) of `labels` and
/// `confidence`; null unless both are CV_8UC1 of one size (confidence may be
/// empty: fully sure). Pure, so any thread may make it.
QImage autoLayerImage(const cv::Mat& labels, const cv::Mat& confidence);

}  // namespace digihead
