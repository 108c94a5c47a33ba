#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "movement/movement_classifier.h"
#include "movement/movement_estimate.h"

namespace digihead {

/// One row of a detection file: the estimate and the class written beside it
/// (empty when there is no estimate).
struct DetectionRow {
  MovementEstimate estimate;
  std::optional<MovementClass> movementClass;
};

/// Detection files (`digihead-cli detect --out FILE.csv`; docs/formats.md,
/// "Movement detections"): header
///   frame,shift_x,shift_y,class,points,inliers,confidence,flags
/// one row per frame, ascending. shift_x/shift_y in full-resolution pixels of
/// frame t (shift = dot − centre, see MovementEstimate), class the Discrete
/// Movement Class as an integer −6 … 6 (negative = Left), flags the
/// MovementFlag bits as a decimal integer. A frame without an estimate has
/// empty shift_x, shift_y and class cells (and kNoEstimate in flags).
/// Readers find columns by name and ignore extra columns (the version-1
/// contract is the eight names above).
std::string formatDetections(const std::vector<MovementEstimate>& estimates, int frameWidth,
                             const MovementClassifier& classifier = MovementClassifier{});

/// Writes formatDetections() atomically. @throws OutputError
void writeDetections(const std::filesystem::path& path, const std::vector<MovementEstimate>& estimates, int frameWidth,
                     const MovementClassifier& classifier = MovementClassifier{});

/// Reads a detection file.
/// @throws InputError naming the file and line (missing column, bad cell,
///         frames not strictly ascending, a shift without its pair)
std::vector<DetectionRow> readDetections(const std::filesystem::path& path);
/// Same, from text in memory (`name` is used in messages).
std::vector<DetectionRow> parseDetections(const std::string& text, const std::string& name);

}  // namespace digihead
