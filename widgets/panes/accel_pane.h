#pragma once

#include <QWidget>
#include <utility>
#include <vector>

#include "drive/accel_stream.h"

namespace digihead {

/// The accelerometer pane (thesis Figures 14, 21): the lateral stream in a
/// window of frames around the current one — raw samples as points, the
/// smoothed stream as a line, the zero baseline in white and the current
/// frame as a vertical marker. Follows the timeline; a click asks for the
/// frame under the cursor, the wheel widens or narrows the window.
class AccelPane : public QWidget {
  Q_OBJECT
 public:
  /// Samples in the smoothing window (itself and the 10 before: thesis 4.5,
  /// reading note 6). Display only; the learners use core/accel's smoothing.
  static constexpr int kSmoothingWindow = 11;

  explicit AccelPane(QWidget* parent = nullptr);

  /// `stream` may be empty (a drive without accel.csv: message() says so).
  void setStream(const AccelStream& stream);
  /// No samples; `message` is shown instead (no drive open, loading, an error).
  void clear(const QString& message);
  /// What the pane says instead of a plot; empty while it shows samples.
  QString message() const { return m_message; }
  void setCurrent(int frame);
  int current() const { return m_current; }
  /// Frames shown either side of the current frame: the window is twice this
  /// wide, or the whole stream when that is shorter.
  void setHalfWindow(int frames);
  int halfWindow() const { return m_half; }
  std::size_t sampleCount() const { return m_frames.size(); }
  /// The smoothed value of sample i (trailing mean over kSmoothingWindow samples).
  double smoothed(std::size_t i) const { return m_smooth[i]; }

  /// Plot geometry (widget px) for tests and clicks.
  QRectF plotRect() const;
  double xOfFrame(double frame) const;
  /// The first and last frame the plot spans: centred on the current frame,
  /// but kept on the stream near its ends.
  std::pair<double, double> shownFrames() const;
  double yOfValue(double v) const;

  QSize sizeHint() const override { return {800, 200}; }
  QSize minimumSizeHint() const override { return {200, 120}; }

 signals:
  void frameRequested(int frame);

 protected:
  void paintEvent(QPaintEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  std::vector<int> m_frames;
  std::vector<double> m_raw;
  std::vector<double> m_smooth;
  QString m_message;  // shown while there are no samples
  double m_range = 1.0;  // |value| at the plot's top/bottom edge
  int m_current = 0;
  int m_half = 150;
};

}  // namespace digihead
