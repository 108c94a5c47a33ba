#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "drive/drive.h"
#include "drive/unreadable_frames.h"
#include "movement/movement_detector.h"
#include "movement/movement_estimate.h"

namespace digihead {

/// How a whole-drive detection runs. Defaults are what the CLI, the
/// evaluation and the benchmark use.
struct DriveDetectionOptions {
  /// Detector options; inputScale and fullWidth are set from the frame mode
  /// and the drive, focalPx from drive.json "intrinsics.fx" when it is 0.
  MovementDetectorOptions detector;
  /// Decoding; empty = the detector's preferredFrameMode() (thesis: colour,
  /// klt: GrayHalf, whose estimates are scaled back to full resolution).
  std::optional<FrameMode> frameMode;
  int lag = 0;       ///< frames between the pair; 0 = the drive's movement_lag
  int workers = 0;   ///< threads; 0 = all cores
  int chunks = 0;    ///< contiguous pieces the frames are split into; 0 = automatic (tests vary it)
  /// Where frames that exist but cannot be decoded go: under its Skip policy
  /// they are recorded there and every frame needing them (t and t+lag) gets
  /// kNoEstimate; under Fail, or if null, the first one is an InputError.
  UnreadableFrames* unreadable = nullptr;
};

/// The movement of every present frame t in `range`, ascending by frame.
/// Frames whose partner t−lag is absent (before the drive, or a gap) get an
/// estimate flagged kNoEstimate. Runs in parallel: each worker walks a
/// contiguous chunk of frames keeping only the decoded frames t−lag … t it
/// still needs, so each frame is decoded once per chunk (lag extra decodes
/// per chunk) and memory stays bounded. Each frame is also prepared once
/// (MovementDetector::prepare(): klt's pyramids and corners) and that is kept
/// instead of the decoded frame, so a frame serving as t and as t−lag is not
/// worked on twice; detectPrepared() gives bit for bit detect()'s result, and
/// since a detection is a pure function of its pair, the result is the same
/// whatever the chunking.
/// @throws std::invalid_argument for an unknown method; InputError for a bad
///         frame (unless options.unreadable skips it); JobCancelled when
///         job.stop is requested
std::vector<MovementEstimate> detectDriveMovement(const Drive& drive, const std::string& method,
                                                  const DriveDetectionOptions& options, const FrameRange& range,
                                                  const JobControl& job);

/// Same for an explicit list of frames t (e.g. the annotated ones); frames
/// not present in the drive get kNoEstimate. The result follows the sorted,
/// de-duplicated list.
std::vector<MovementEstimate> detectDriveMovement(const Drive& drive, const std::string& method,
                                                  const DriveDetectionOptions& options, std::vector<int> frames,
                                                  const JobControl& job);

/// The detection of one frame t with the point vectors behind it (what the
/// workbench draws), read from `frames` (one of the drive's sources, e.g. a
/// clone per thread) exactly as a drive run reads it: the same decoding and
/// detector options, so the estimate equals detectDriveMovement()'s for t.
/// If t or t−lag is absent the estimate is flagged kNoEstimate and has no vectors.
/// @throws std::invalid_argument for an unknown method; InputError for a bad frame
MovementDetection detectFrameMovement(const Drive& drive, FrameSource& frames, const std::string& method,
                                      const DriveDetectionOptions& options, int frame);

/// The detector options a drive run uses (documented on DriveDetectionOptions).
MovementDetectorOptions driveDetectorOptions(const Drive& drive, const FrameSource& frames, FrameMode mode,
                                             MovementDetectorOptions base);

}  // namespace digihead
