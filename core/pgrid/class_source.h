#pragma once

#include <string>
#include <vector>

#include "common/progress.h"
#include "drive/drive.h"
#include "drive/unreadable_frames.h"
#include "pgrid/frame_classes.h"

namespace digihead {

/// Horizontal shifts (FrameShifts) of a drive's frames from a named source:
///  - "annotations": the hand-placed dots (annotations/movement.csv);
///  - "truth": the exact dots (truth/movement.csv);
///  - a detector name ("thesis", "klt"): the detector is run on `frames`
///    (all present frames if `frames` is empty); estimates flagged
///    kNoEstimate are left out;
///  - a calibrated detector ("klt-cal"): the same, calibrated on the drive's
///    own hand dots (visualMethodEstimates());
///  - anything else: a detection CSV file (readDetectionShifts()).
/// @throws InputError for a bad file, JobCancelled when stopped
/// `unreadable`: where frames that cannot be decoded go (see
/// DriveDetectionOptions::unreadable); null = the first one is an InputError.
FrameShifts loadShifts(const Drive& drive, const std::string& source, const std::vector<int>& frames,
                       const JobControl& job = {}, UnreadableFrames* unreadable = nullptr);

}  // namespace digihead
