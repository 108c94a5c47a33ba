#pragma once

#include <functional>
#include <map>
#include <set>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "common/progress.h"
#include "movement/movement_estimate.h"

namespace digihead {

/// Horizontal content shift (frame px, positive = right) from frame `from` to
/// frame `to` by a detection: the sum of shiftX / lag over the frames in
/// (from, to]. Frames without a valid estimate add nothing; 0 when to ≤ from.
/// `lag` < 1 counts as 1.
double detectedShiftBetween(const std::map<int, MovementEstimate>& detected, int lag, int from, int to);

/// Carry (the workbench's C): `mask` (CV_8UC1 labels) translated sideways by
/// `dx` whole pixels. Labels move unchanged, never blended; what slides in is
/// 0 (unannotated) and what slides out is lost.
cv::Mat carryMaskSideways(const cv::Mat& mask, int dx);

/// Why propagateMask() stopped before `count` frames (or that it did not).
enum class PropagationStop {
  Count,     ///< all `count` frames got a mask
  DriveEnd,  ///< the next frame is past `lastFrame`
  HandMask,  ///< the next frame already has a hand mask
  Cancelled  ///< the job's stop token
};

/// One carried frame.
struct PropagatedMask {
  int frame = 0;
  int dx = 0;  ///< whole-pixel shift from the source frame
  cv::Mat mask;
};

/// How a propagation ended.
struct PropagationEnd {
  PropagationStop stop = PropagationStop::Count;
  int stopFrame = -1;  ///< HandMask/Cancelled: the frame not carried; DriveEnd: lastFrame; Count: −1
  int carried = 0;     ///< frames that got a mask
};

struct Propagation {
  std::vector<PropagatedMask> masks;  ///< frames t+1, t+2, … in order
  PropagationEnd end;
};

/// Propagate: carries `mask` of frame `frame` over the frames frame+1 …
/// frame+count by the detected movement. Frame t+k gets exactly what Carry
/// gives it with frame t's mask the nearest earlier one:
/// carryMaskSideways(mask, round(detectedShiftBetween(detected, lag, t, t+k))).
/// Rounding the sum rather than each step keeps sub-pixel movement (3.5 px a
/// frame moves 35 px over 10 frames, not 40). Stops before the first frame
/// in `handMasks` (a hand mask is newer knowledge than a carry: it is neither
/// overwritten nor carried through) and after `lastFrame`. Frames without a
/// valid estimate carry the mask unmoved, as Carry does. Reports progress per
/// frame and checks `job`'s stop token before each.
Propagation propagateMask(const cv::Mat& mask, int frame, int count, const std::map<int, MovementEstimate>& detected,
                          int lag, int lastFrame, const std::set<int>& handMasks, const JobControl& job = {});

/// propagateMask() handing each mask to `sink` as it is made instead of
/// keeping them all (a long run at 1280×720 would hold ~1 MB a frame). A sink
/// that returns false found the frame taken (a hand mask saved meanwhile):
/// the run stops there as HandMask.
using PropagationSink = std::function<bool(const PropagatedMask&)>;
PropagationEnd propagateMaskInto(const cv::Mat& mask, int frame, int count,
                                 const std::map<int, MovementEstimate>& detected, int lag, int lastFrame,
                                 const std::set<int>& handMasks, const PropagationSink& sink, const JobControl& job = {});

}  // namespace digihead
