#include "annotate/representative_frame.h"

#include <limits>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/progress.h"
#include "drive/frame_source.h"

namespace digihead {

namespace {

constexpr int kBins = 8;  // a channel's bins: 512 colours in all, coarse enough to ignore noise and light shifts

}  // namespace

cv::Mat appearanceHistogram(const cv::Mat& bgr, const RegionOfInterest& roi) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat out(1, kBins * kBins * kBins, CV_32F, cv::Scalar(0));
  const cv::Mat part = bgr(roi.rect(bgr.size()));
  if (part.empty()) return out;
  constexpr int kShift = 8 - 3;  // 256 levels → 8 bins
  static_assert(kBins == 1 << 3);
  float* h = out.ptr<float>();
  for (int y = 0; y < part.rows; ++y) {
    const cv::Vec3b* row = part.ptr<cv::Vec3b>(y);
    for (int x = 0; x < part.cols; ++x)
      h[((row[x][0] >> kShift) * kBins + (row[x][1] >> kShift)) * kBins + (row[x][2] >> kShift)] += 1;
  }
  out /= static_cast<double>(part.total());
  return out;
}

std::size_t medoidIndex(const std::vector<cv::Mat>& histograms) {
  if (histograms.empty()) throw std::invalid_argument("no histograms to choose a medoid from");
  const std::size_t n = histograms.size();
  std::vector<double> sum(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = cv::norm(histograms[i], histograms[j], cv::NORM_L1);
      sum[i] += d;
      sum[j] += d;
    }
  std::size_t best = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (sum[i] < sum[best]) best = i;
  return best;
}

int representativeFrame(FrameSource& frames, const std::vector<int>& candidates, const RegionOfInterest& roi,
                        std::size_t maxCompared, const JobControl& job) {
  std::vector<int> compared;
  if (candidates.size() <= maxCompared || maxCompared == 0) {
    compared = candidates;
  } else {
    for (std::size_t k = 0; k < maxCompared; ++k)
      compared.push_back(candidates[(2 * k + 1) * candidates.size() / (2 * maxCompared)]);
  }
  std::vector<cv::Mat> histograms;
  std::vector<int> read;
  for (std::size_t i = 0; i < compared.size(); ++i) {
    if (job.stopRequested()) throw JobCancelled{};
    try {
      histograms.push_back(appearanceHistogram(frames.read(compared[i], FrameMode::Color), roi));
      read.push_back(compared[i]);
    } catch (const UnreadableFrameError&) {
    }
    job.report(i + 1, compared.size());
  }
  if (read.empty()) throw std::invalid_argument("none of the candidate frames can be read");
  return read[medoidIndex(histograms)];
}

}  // namespace digihead
