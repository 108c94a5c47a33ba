#include "synth/annotation_simulator.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "synth/synth_random.h"

namespace digihead {

bool isAnnotatedFrame(int frame, bool turning, int lag, const HumanAnnotatorModel& m) {
  if (frame < lag) return false;
  return frame % m.everyFrames == 0 || (turning && frame % m.turningEveryFrames == 0);
}

MovementDot simulateHandDot(const MovementDot& truth, cv::Size size, std::uint64_t seed, const HumanAnnotatorModel& m) {
  SynthRandom r(seed, 0xD07);
  const double scale = size.width / 640.0;
  double x = truth.x + r.normal(0, m.dotSigmaPx * scale), y = truth.y + r.normal(0, m.dotSigmaPx * scale);
  if (r.chance(m.blunderRate)) {
    x += r.normal(0, m.blunderSigmaPx * scale);
    y += r.normal(0, 0.5 * m.blunderSigmaPx * scale);
  }
  MovementDot d;
  d.frame = truth.frame;
  d.x = std::clamp(std::round(x), 0.0, size.width - 1.0);
  d.y = std::clamp(std::round(y), 0.0, size.height - 1.0);
  return d;
}

cv::Mat simulateHandRegions(const cv::Mat& truth, std::uint64_t seed, const HumanAnnotatorModel& m) {
  SynthRandom r(seed, 0xB7A5);
  const double scale = truth.cols / 640.0;
  const int brush = std::max(1, static_cast<int>(std::lround(m.brushRadiusPx * scale)));
  const int margin = std::max(0, static_cast<int>(std::lround(m.borderMarginPx * scale)));
  const cv::Mat inner = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * (brush + margin) + 1, 2 * (brush + margin) + 1));
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * brush + 1, 2 * brush + 1));
  cv::Mat out(truth.size(), CV_8UC1, cv::Scalar(kUnannotated));
  for (const unsigned char label : {kUnsafe, kSafe}) {
    cv::Mat region = truth == label, painted;
    // Where the whole brush (plus margin) fits, the person paints; the
    // strokes then reach a brush radius around those places.
    cv::erode(region, painted, inner, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(255));
    cv::dilate(painted, painted, disc);
    painted &= region;
    out.setTo(label, painted);
  }
  // Missed patches: a smooth random field, thresholded.
  if (m.gapFraction > 0) {
    cv::Mat field(std::max(2, truth.rows / 24), std::max(2, truth.cols / 24), CV_32FC1);
    for (int y = 0; y < field.rows; ++y)
      for (int x = 0; x < field.cols; ++x) field.at<float>(y, x) = static_cast<float>(r.uniform());
    cv::resize(field, field, truth.size(), 0, 0, cv::INTER_CUBIC);
    cv::GaussianBlur(field, field, cv::Size(0, 0), 6 * scale + 1);
    cv::Mat sorted = field.reshape(1, 1).clone();
    cv::sort(sorted, sorted, cv::SORT_ASCENDING);
    const float threshold = sorted.at<float>(0, static_cast<int>(std::clamp(1 - m.gapFraction, 0.0, 1.0) * (sorted.cols - 1)));
    out.setTo(kUnannotated, field > threshold);
  }
  // One small spill: a dab of a neighbouring label over a border.
  if (r.chance(m.mistakeRate)) {
    cv::Mat edges;
    cv::Mat safe = truth == kSafe, dil;
    cv::dilate(safe, dil, disc);
    edges = dil & ~safe & (truth == kUnsafe);
    std::vector<cv::Point> pts;
    cv::findNonZero(edges, pts);
    if (!pts.empty()) {
      const cv::Point p = pts[static_cast<std::size_t>(r.uniform() * static_cast<double>(pts.size())) % pts.size()];
      const unsigned char wrong = r.chance(0.5) ? kSafe : kUnsafe;
      cv::circle(out, p, brush, cv::Scalar(wrong), cv::FILLED);
    }
  }
  return out;
}

}  // namespace digihead
