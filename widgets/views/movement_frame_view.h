#pragma once

#include <QPointF>
#include <optional>
#include <vector>

#include "movement/movement_classifier.h"
#include "movement/movement_estimate.h"
#include "views/frame_view.h"

namespace digihead {

/// One matched point pair of a detector, in full-resolution pixel
/// coordinates: `from` in frame t−lag, `to` in frame t.
struct PointVector {
  QPointF from;
  QPointF to;
  bool inlier = true;
};

/// What a movement detector proposes for frame t, with the vectors behind it.
struct MovementSuggestion {
  MovementEstimate estimate;
  std::vector<PointVector> vectors;
};

/// A frame of the movement-dot pane (thesis Figures 11, 13): the vertical
/// centre line, and on frame t the aqua dot, the class bands and the
/// detector's suggestion with its inlier/outlier vectors. On an interactive
/// view a left click places the dot and a drag moves it; dotEdited() fires
/// on release (one undo step per gesture).
class MovementFrameView : public FrameView {
  Q_OBJECT
 public:
  explicit MovementFrameView(bool interactive, QWidget* parent = nullptr);

  /// The dot in image coordinates (pixel centres on integers), or none.
  void setDot(std::optional<QPointF> dot);
  std::optional<QPointF> dot() const { return m_dragging ? m_dragDot : m_dot; }
  void setSuggestion(std::optional<MovementSuggestion> s);
  void setShowSuggestion(bool on);
  bool showSuggestion() const { return m_showSuggestion; }
  const std::optional<MovementSuggestion>& suggestion() const { return m_suggestion; }
  void setBands(const MovementClassifier* classifier);  ///< nullptr hides the bands
  void setCaption(const QString& text);

 signals:
  /// The user placed or moved the dot (image coordinates).
  void dotEdited(QPointF dot);

 protected:
  void paintOverlay(QPainter& p, const QRect& exposed) override;
  void paintEvent(QPaintEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;

 private:
  QPointF imagePointOf(const QPointF& widgetPos) const;

  bool m_interactive;
  std::optional<QPointF> m_dot;
  std::optional<QPointF> m_dragDot;
  bool m_dragging = false;
  std::optional<MovementSuggestion> m_suggestion;
  bool m_showSuggestion = true;
  const MovementClassifier* m_bands = nullptr;
  QString m_caption;
};

}  // namespace digihead
