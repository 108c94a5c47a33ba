#pragma once

#include <QWidget>
#include <map>
#include <set>

#include "movement/movement_classifier.h"

namespace digihead {

/// The frame scrubber: a track over [first, last] with the current frame's
/// handle, tick marks for movement-annotated (aqua, upper row) and
/// region-annotated (orange, lower row) frames, and an optional colour strip
/// of detected movement classes. Click or drag to scrub; emits
/// frameRequested(). Holds no focus, so keys keep going to the window's actions.
class TimelineWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineWidget(QWidget* parent = nullptr);

  void setRange(int first, int last);
  void setCurrent(int frame);
  int current() const { return m_current; }
  int first() const { return m_first; }
  int last() const { return m_last; }
  void setMovementMarks(std::set<int> frames);
  void setRegionMarks(std::set<int> frames);
  /// Detected class per frame (the movement detector fills this in); `bands` sets the colour scale.
  void setDetectedClasses(std::map<int, MovementClass> classes, int bands);
  const std::map<int, MovementClass>& detectedClasses() const { return m_classes; }

  /// Review doubt per frame (0 … 1, ReviewQueue's scores): drawn as a fourth
  /// row in magenta, scaled to the drive's range (doubtBrightness()); empty
  /// hides the row.
  void setDoubt(std::map<int, double> doubt);
  const std::map<int, double>& doubt() const { return m_doubt; }
  /// How bright (kMinDoubtBrightness … 1) the row draws a doubt: the drive's
  /// least doubtful frame dimmest, its most doubtful full magenta. Real doubts
  /// cluster (0.05–0.4 on the sample drives), so drawn as they are the row
  /// hardly showed against the dark track; the order is what the row is for.
  double doubtBrightness(double doubt) const;
  static constexpr double kMinDoubtBrightness = 0.2;

  /// x (widget px) of a frame's centre on the track, and the inverse.
  double xOf(int frame) const;
  int frameAt(double x) const;

  QSize sizeHint() const override { return {800, 46}; }
  QSize minimumSizeHint() const override { return {200, 46}; }

 signals:
  void frameRequested(int frame);

 protected:
  void paintEvent(QPaintEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;

 private:
  QRectF track() const;
  int m_first = 0;
  int m_last = -1;
  int m_current = 0;
  std::set<int> m_movement;
  std::set<int> m_regions;
  std::map<int, MovementClass> m_classes;
  std::map<int, double> m_doubt;
  double m_doubtMin = 0, m_doubtMax = 0;
  int m_bands = 6;
};

}  // namespace digihead
