#include "movement/thesis_point_detector.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "movement/vector_composition.h"

namespace digihead {

namespace {

constexpr int kMargin = 16;  // the largest block size: every block of every size fits
constexpr double kGlareLevel = 250;
constexpr double kGlareFraction = 0.25;

// Mean colour of every s×s block, indexed by the block's top-left pixel.
cv::Mat blockMeans(const cv::Mat& integral, int s) {
  const int w = integral.cols - s, h = integral.rows - s;
  cv::Mat a = integral(cv::Rect(s, s, w, h)) - integral(cv::Rect(s, 0, w, h)) - integral(cv::Rect(0, s, w, h)) +
              integral(cv::Rect(0, 0, w, h));
  cv::Mat f;
  a.convertTo(f, CV_32F, 1.0 / (s * s));
  return f;
}

double glareFraction(const cv::Mat& frame) {
  cv::Mat grey;
  if (frame.channels() == 3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  else grey = frame;
  return static_cast<double>(cv::countNonZero(grey >= kGlareLevel)) / static_cast<double>(grey.total());
}

}  // namespace

std::vector<ThesisPointDetector::Point> ThesisPointDetector::interestingPoints(const cv::Mat& frame) {
  std::vector<Point> points;
  const int dw = frame.cols - 2 * kMargin, dh = frame.rows - 2 * kMargin;
  if (dw <= 0 || dh <= 0) return points;
  const int ch = frame.channels();
  cv::Mat integral;
  cv::integral(frame, integral, CV_32S);

  std::vector<cv::Mat> means;
  cv::Mat interest(dh, dw, CV_32FC(ch), cv::Scalar::all(0));
  cv::Mat diff;
  for (int s : kBlockSizes) {
    const int h = s / 2;
    means.push_back(blockMeans(integral, s));
    const cv::Mat& b = means.back();
    auto roi = [&](int ox, int oy) { return b(cv::Rect(kMargin + ox, kMargin + oy, dw, dh)); };
    cv::absdiff(roi(-s, -h), roi(0, -h), diff);  // left vs right
    interest += diff;
    cv::absdiff(roi(-h, -s), roi(-h, 0), diff);  // above vs below
    interest += diff;
  }
  cv::Mat interestGrey;
  if (ch == 1) interestGrey = interest;
  else cv::transform(interest, interestGrey, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));

  cv::Mat dilated;
  const int r = kSuppressionRadius;
  cv::dilate(interestGrey, dilated, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1)));
  std::vector<Point> candidates;
  for (int y = 0; y < dh; ++y) {
    const float* iv = interestGrey.ptr<float>(y);
    const float* dv = dilated.ptr<float>(y);
    for (int x = 0; x < dw; ++x)
      if (iv[x] >= kMinInterest && iv[x] >= dv[x]) candidates.push_back({{x + kMargin, y + kMargin}, iv[x], {}});
  }
  // Most interesting first; ties by position so the result never depends on sort internals.
  std::sort(candidates.begin(), candidates.end(), [](const Point& a, const Point& b) {
    if (a.interest != b.interest) return a.interest > b.interest;
    if (a.pos.y != b.pos.y) return a.pos.y < b.pos.y;
    return a.pos.x < b.pos.x;
  });
  // Plateaus (a straight edge) give runs of equal maxima: keep one per radius.
  cv::Mat taken(frame.rows, frame.cols, CV_8U, cv::Scalar(0));
  for (auto& c : candidates) {
    if (static_cast<int>(points.size()) >= kMaxPoints) break;
    if (taken.at<unsigned char>(c.pos)) continue;
    cv::rectangle(taken, cv::Rect(c.pos.x - r, c.pos.y - r, 2 * r + 1, 2 * r + 1), cv::Scalar(1), cv::FILLED);
    points.push_back(std::move(c));
  }
  for (auto& p : points) {
    p.descriptor.reserve(static_cast<std::size_t>(4 * ch) * std::size(kBlockSizes));
    for (std::size_t k = 0; k < std::size(kBlockSizes); ++k) {
      const int s = kBlockSizes[k], h = s / 2;
      const cv::Mat& b = means[k];
      const cv::Point offsets[4] = {{-s, -h}, {0, -h}, {-h, -s}, {-h, 0}};
      for (const auto& o : offsets) {
        const float* v = b.ptr<float>(p.pos.y + o.y) + (p.pos.x + o.x) * ch;
        for (int c = 0; c < ch; ++c) p.descriptor.push_back(v[c]);
      }
    }
  }
  return points;
}

MovementDetection ThesisPointDetector::detect(const cv::Mat& earlier, const cv::Mat& later) const {
  checkPair(earlier, later);
  MovementDetection out;
  MovementEstimate& e = out.estimate;
  const double scale = m_options.inputScale;
  if (glareFraction(later) > kGlareFraction) e.flags |= kGlare;

  const auto from = interestingPoints(earlier);
  const auto to = interestingPoints(later);
  if (static_cast<int>(from.size()) < kMinVectors || static_cast<int>(to.size()) < kMinVectors) {
    e.flags |= kUniformTexture | kTooFewPoints | kNoEstimate;
    e.points = static_cast<int>(std::min(from.size(), to.size()));
    return out;
  }
  const double maxDx = m_options.maxShiftFraction * earlier.cols;
  const double maxDy = m_options.maxShiftYFraction * earlier.rows;
  std::vector<cv::Point2d> shifts;
  std::vector<std::pair<cv::Point, cv::Point>> pairs;
  for (const auto& a : from) {
    int best = -1;
    float bestDist = 0;
    for (std::size_t j = 0; j < to.size(); ++j) {
      const auto& b = to[j];
      if (std::abs(b.pos.x - a.pos.x) > maxDx || std::abs(b.pos.y - a.pos.y) > maxDy) continue;
      float d = 0;
      for (std::size_t k = 0; k < a.descriptor.size(); ++k) d += std::abs(a.descriptor[k] - b.descriptor[k]);
      if (best < 0 || d < bestDist) {
        best = static_cast<int>(j);
        bestDist = d;
      }
    }
    if (best < 0) continue;
    const cv::Point b = to[static_cast<std::size_t>(best)].pos;
    pairs.emplace_back(a.pos, b);
    shifts.emplace_back(b.x - a.pos.x, b.y - a.pos.y);
  }
  e.points = static_cast<int>(shifts.size());
  if (e.points < kMinVectors) {
    e.flags |= kTooFewPoints | kNoEstimate;
    return out;
  }
  const VectorComposition c = composeVectors(shifts);
  e.inliers = c.keptCount;
  e.shiftX = c.result.x * scale;
  e.shiftY = c.result.y * scale;
  // Share of vectors that agree, discounted when there are few of them.
  e.confidence = static_cast<double>(c.keptCount) / e.points * std::min(1.0, c.keptCount / 20.0);
  // Input pixel centres map to full resolution as (p + 0.5)·scale − 0.5.
  auto full = [scale](cv::Point p) { return cv::Point2d((p.x + 0.5) * scale - 0.5, (p.y + 0.5) * scale - 0.5); };
  out.vectors.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) out.vectors.push_back({full(pairs[i].first), full(pairs[i].second), c.kept[i]});
  return out;
}

}  // namespace digihead
