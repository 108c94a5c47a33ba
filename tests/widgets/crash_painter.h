#pragma once
// What digihead_crash_painter (crash_painter.cpp) paints, shared with the
// test that kills it (crash_recovery_test.cpp). Image coordinates: pixel
// (x, y) has its centre at (x, y); the test drive's frames are 64x48.

#include <QPointF>
#include <array>

#include "drive/annotation_store.h"

namespace digihead::crash_painter {

struct Stroke {
  RegionLabel label;
  int brush;  ///< diameter, frame pixels
  QPointF from, to;
};

/// "once" mode: a safe and an unsafe stroke, then an eraser stroke through the left band.
inline const std::array<Stroke, 3> kOnceStrokes = {{
    {kSafe, 5, {24, 12}, {56, 12}},
    {kUnsafe, 5, {24, 36}, {56, 36}},
    {kUnannotated, 3, {8, 4}, {8, 44}},
}};

constexpr int kFrameWidth = 64, kFrameHeight = 48;

/// "strokes" mode: stroke i runs along row strokeRow(i) from x = kStrokeFromX to kStrokeToX.
constexpr int kStrokeRows = 7;
constexpr int kStrokeBrush = 3;
constexpr int kMovesPerStroke = 8;
constexpr double kStrokeFromX = 2;
constexpr double kStrokeToX = 61;
constexpr int strokeRow(int i) { return 3 + 6 * i; }
constexpr RegionLabel strokeLabel(int i) { return i % 2 == 0 ? kSafe : kUnsafe; }

}  // namespace digihead::crash_painter
