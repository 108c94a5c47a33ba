#include "annotate/mask_propagation.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace digihead {

double detectedShiftBetween(const std::map<int, MovementEstimate>& detected, int lag, int from, int to) {
  if (to <= from) return 0;
  const double perFrame = std::max(1, lag);  // a detection's shiftX spans `lag` frames
  double dx = 0;
  for (auto it = detected.upper_bound(from); it != detected.end() && it->first <= to; ++it)
    if (it->second.valid()) dx += it->second.shiftX / perFrame;
  return dx;
}

cv::Mat carryMaskSideways(const cv::Mat& mask, int dx) {
  cv::Mat carried = cv::Mat::zeros(mask.size(), CV_8UC1);
  const int w = mask.cols - std::abs(dx);
  if (w > 0) mask(cv::Rect(std::max(0, -dx), 0, w, mask.rows)).copyTo(carried(cv::Rect(std::max(0, dx), 0, w, mask.rows)));
  return carried;
}

PropagationEnd propagateMaskInto(const cv::Mat& mask, int frame, int count,
                                 const std::map<int, MovementEstimate>& detected, int lag, int lastFrame,
                                 const std::set<int>& handMasks, const PropagationSink& sink, const JobControl& job) {
  PropagationEnd end;
  const std::size_t total = static_cast<std::size_t>(std::max(0, count));
  for (int k = 1; k <= count; ++k) {
    const int f = frame + k;
    if (job.stopRequested()) return {PropagationStop::Cancelled, f, end.carried};
    if (f > lastFrame) return {PropagationStop::DriveEnd, lastFrame, end.carried};
    if (handMasks.count(f)) return {PropagationStop::HandMask, f, end.carried};
    const int dx = static_cast<int>(std::lround(detectedShiftBetween(detected, lag, frame, f)));
    if (!sink({f, dx, carryMaskSideways(mask, dx)})) return {PropagationStop::HandMask, f, end.carried};
    ++end.carried;
    job.report(static_cast<std::size_t>(k), total);
  }
  return end;
}

Propagation propagateMask(const cv::Mat& mask, int frame, int count, const std::map<int, MovementEstimate>& detected,
                          int lag, int lastFrame, const std::set<int>& handMasks, const JobControl& job) {
  Propagation out;
  out.end = propagateMaskInto(
      mask, frame, count, detected, lag, lastFrame, handMasks,
      [&out](const PropagatedMask& m) {
        out.masks.push_back(m);
        return true;
      },
      job);
  return out;
}

}  // namespace digihead
