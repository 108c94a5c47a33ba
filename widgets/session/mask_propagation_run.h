#pragma once

#include <QString>
#include <functional>

#include <opencv2/core/mat.hpp>

#include "annotate/mask_propagation.h"
#include "jobs/job_runner.h"

namespace digihead {

class DriveSession;

/// How a Propagate run ended, for the window's status line.
struct PropagationRun {
  int frame = 0;         ///< the frame whose mask was carried
  int driveEnd = 0;      ///< the drive's last frame when the run started
  int written = 0;       ///< masks written (kept when a later write failed)
  PropagationEnd end;    ///< where and why the carry stopped
  JobResult result;      ///< Finished, Cancelled, or Failed with the error
};

/// Starts Edit ▸ Propagate as a job on `jobs`: frame `frame`'s `mask` carried
/// over up to `count` following frames of the session's drive by its detected
/// movement. What the worker reads is copied now (only the run's estimates: a
/// drive can hold 100,000); each mask is written atomically, and a mask saved
/// meanwhile stops the run instead of being replaced. `done` runs on the
/// runner's thread. Returns the job's id.
int startMaskPropagation(JobRunner& jobs, const DriveSession& session, const cv::Mat& mask, int frame, int count,
                         std::function<void(const PropagationRun&)> done);

/// "Frames 11–20 got frame 10's mask; stopped at frame 21, which has a hand mask (kept)."
/// Failed runs say what failed (the window shows them as errors).
QString propagationMessage(const PropagationRun& run);

}  // namespace digihead
