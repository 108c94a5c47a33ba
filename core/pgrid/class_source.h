#pragma once

#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "common/progress.h"
#include "drive/drive.h"
#include "drive/unreadable_frames.h"
#include "pgrid/frame_classes.h"

namespace digihead {

/// What gives a frame its movement class (and so the grid it trains or is
/// annotated by). Parsed once where a person names it — a CLI option, a GUI
/// choice — by parseClassSource(), then passed on as this value.
struct HandDots {  ///< the hand-placed dots, annotations/movement.csv
  bool operator==(const HandDots&) const = default;
};
struct TruthDots {  ///< the exact dots of a synthetic drive, truth/movement.csv
  bool operator==(const TruthDots&) const = default;
};
struct VisualMethod {  ///< a visual method run on the frames: one of visualMethodNames()
  std::string name;
  bool operator==(const VisualMethod&) const = default;
};
struct DetectionFile {  ///< a detection CSV (`digihead-cli detect --out`)
  std::filesystem::path csv;
  bool operator==(const DetectionFile&) const = default;
};
using ClassSource = std::variant<HandDots, TruthDots, VisualMethod, DetectionFile>;

/// "annotations", "truth", a visual method ("klt", "klt-cal", …), or the path
/// of a detection CSV (a word with a '/' or a '.', or an existing file).
/// @throws std::invalid_argument for any other word, listing the choices
ClassSource parseClassSource(const std::string& text);
/// The text parseClassSource() reads back (reports, settings, JSON).
std::string classSourceName(const ClassSource& source);
/// The named sources a person chooses from, in this order: every visual
/// method (the default, klt, first), then "annotations" and "truth".
std::vector<std::string> classSourceNames();

/// Horizontal shifts (FrameShifts) of a drive's frames from `source`:
///  - HandDots / TruthDots: the dots of annotations/ or truth/;
///  - VisualMethod: the method is run on `frames` (all present frames if
///    `frames` is empty); estimates flagged kNoEstimate are left out; a
///    calibrated method ("klt-cal") calibrates on the drive's own hand dots;
///  - DetectionFile: the file's rows (readDetectionShifts()).
/// A source the drive does not have (no movement.csv in that folder, no such
/// file) is an error, not an empty result.
/// @throws InputError naming the missing or bad file, JobCancelled when stopped
/// `unreadable`: where frames that cannot be decoded go (see
/// DriveDetectionOptions::unreadable); null = the first one is an InputError.
FrameShifts loadShifts(const Drive& drive, const ClassSource& source, const std::vector<int>& frames,
                       const JobControl& job = {}, UnreadableFrames* unreadable = nullptr);

/// The drive's hand dots as shifts, or none when it has no
/// annotations/movement.csv: what classes a training frame first, before any
/// ClassSource (a drive without dots is classed by that source alone).
/// @throws InputError for a bad movement.csv
FrameShifts handDotShifts(const Drive& drive);

/// Which masks a stage reads: the hand-painted ones or the exact truth.
enum class MaskSource { Hand, Truth };
/// "annotations" → Hand, "truth" → Truth. @throws std::invalid_argument otherwise
MaskSource parseMaskSource(const std::string& text);
std::string maskSourceName(MaskSource source);
/// DRIVE/annotations or DRIVE/truth.
std::filesystem::path maskFolder(const Drive& drive, MaskSource source);

}  // namespace digihead
