#include "annotate/review_order.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

namespace digihead {

double regionDoubt(const cv::Mat& confidence, double unsureBand) {
  if (confidence.empty() || confidence.type() != CV_8UC1) return 0;
  std::size_t unsure = 0;
  for (int y = 0; y < confidence.rows; ++y) {
    const uchar* row = confidence.ptr<uchar>(y);
    for (int x = 0; x < confidence.cols; ++x) unsure += std::abs(row[x] / 255.0 - 0.5) < unsureBand;
  }
  return static_cast<double>(unsure) / static_cast<double>(confidence.total());
}

std::vector<FrameDoubt> reviewOrder(const std::vector<FrameEvidence>& evidence, const std::vector<int>& handFrames,
                                    const ReviewOrderOptions& options) {
  const std::set<int> hand(handFrames.begin(), handFrames.end());
  const double far = std::max(1, options.farFrames);
  std::vector<FrameDoubt> out;
  out.reserve(evidence.size());
  for (const FrameEvidence& e : evidence) {
    if (hand.count(e.frame)) continue;
    FrameDoubt d;
    d.frame = e.frame;
    d.region = std::clamp(e.regionDoubt, 0.0, 1.0);
    d.movement = e.movementConfidence ? 1.0 - std::clamp(*e.movementConfidence, 0.0, 1.0) : 1.0;
    d.distance = 1.0;
    if (!hand.empty()) {
      const auto after = hand.lower_bound(e.frame);
      int gap = after != hand.end() ? *after - e.frame : std::numeric_limits<int>::max();
      if (after != hand.begin()) gap = std::min(gap, e.frame - *std::prev(after));
      d.distance = std::min(1.0, gap / far);
    }
    d.score = options.regionWeight * d.region + options.movementWeight * d.movement + options.distanceWeight * d.distance;
    out.push_back(d);
  }
  std::stable_sort(out.begin(), out.end(), [](const FrameDoubt& a, const FrameDoubt& b) {
    return a.score != b.score ? a.score > b.score : a.frame < b.frame;
  });
  return out;
}

}  // namespace digihead
