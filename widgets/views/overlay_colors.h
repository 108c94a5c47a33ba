#pragma once

#include <QColor>
#include <algorithm>

namespace digihead {

// The workbench's colours, defined once so panes, tests and screenshots agree.
inline const QColor kDotColor(0, 255, 255);         ///< the hand-placed movement dot (thesis: aqua)
inline const QColor kSuggestionColor(255, 0, 255);  ///< the detector's suggested dot
inline const QColor kCentreLineColor(255, 235, 59); ///< vertical centre line of both frames
inline const QColor kInlierColor(60, 220, 90);      ///< point vectors kept by outlier rejection
inline const QColor kOutlierColor(255, 120, 40);    ///< point vectors rejected as outliers
inline const QColor kSafeColor(0, 80, 255);         ///< region label 1 (thesis: blue)
inline const QColor kUnsafeColor(235, 20, 20);      ///< region label 2 (thesis: red)
inline const QColor kAutoSafeColor(0, 200, 170);    ///< the auto layer's safe (teal, unlike the hand mask's blue)
inline const QColor kAutoUnsafeColor(255, 170, 0);  ///< the auto layer's unsafe (amber, unlike the hand mask's red)
inline const QColor kDoubtColor(230, 60, 230);      ///< the timeline's doubt row (brighter = more doubtful)
inline const QColor kRegionMarkColor(255, 165, 0);  ///< timeline tick of a region-annotated frame
inline const QColor kAccelRawColor(120, 200, 120);  ///< raw lateral samples (thesis Fig. 14: green)
inline const QColor kAccelSmoothColor(40, 255, 40); ///< smoothed lateral stream
inline const QColor kBaselineColor(255, 255, 255);  ///< zero-acceleration baseline (thesis: white)

/// Colour of a movement class on a diverging scale: Left (negative) blue-ish,
/// Center grey, Right (positive) orange-ish, saturating at ±bands.
inline QColor movementClassColor(int cls, int bands) {
  const double t = std::clamp(cls / double(std::max(1, bands)), -1.0, 1.0);
  if (t < 0) return QColor::fromHsvF(0.58, -t, 0.55 + 0.45 * -t);
  return QColor::fromHsvF(0.08, t, 0.55 + 0.45 * t);
}

}  // namespace digihead
