#include "appearance/block_features.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "appearance/appearance_annotation.h"
#include "appearance/block_labels.h"
#include "drive/annotation_store.h"

namespace digihead {
namespace {

cv::Mat randomImage(cv::Size size, unsigned seed) {
  cv::Mat m(size, CV_8UC3);
  std::mt19937 rng(seed);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<unsigned char>(rng() % 256), static_cast<unsigned char>(rng() % 256),
                                        static_cast<unsigned char>(rng() % 256));
  return m;
}

// Mean and standard deviation over a rectangle by a plain loop over pixels.
double naiveMean(const cv::Mat& img, const cv::Rect& r, int channel) {
  double s = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) s += img.ptr<unsigned char>(y)[x * img.channels() + channel];
  return s / r.area();
}
double naiveStd(const cv::Mat& grey, const cv::Rect& r) {
  const double m = naiveMean(grey, r, 0);
  double q = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) q += (grey.at<unsigned char>(y, x) - m) * (grey.at<unsigned char>(y, x) - m);
  return std::sqrt(q / r.area());
}

TEST(AppearanceFeatures, MatchANaiveComputationIncludingPartialBlocks) {
  const cv::Size size(37, 23);  // 8×5 blocks of 5 px, the last column and row partial
  const cv::Mat bgr = randomImage(size, 3);
  const int b = 5;
  const CellLayout layout{size, b};
  cv::Mat prior(layout.rows(), layout.cols(), CV_32FC1);
  for (int i = 0; i < static_cast<int>(prior.total()); ++i) prior.at<float>(i) = static_cast<float>(i) / 100.0f;
  prior.at<float>(1, 2) = std::nanf("");
  const cv::Mat f = BlockFeatures::compute(bgr, b, prior);
  ASSERT_EQ(f.rows, 8 * 5);
  ASSERT_EQ(f.cols, BlockFeatures::kCount);
  const BlockFeatures::Channels ch = BlockFeatures::channels(bgr);
  for (int by = 0; by < layout.rows(); ++by)
    for (int bx = 0; bx < layout.cols(); ++bx) {
      const float* row = f.ptr<float>(by * layout.cols() + bx);
      // Windows by hand: the block grown by ρ blocks, clipped.
      const auto win = [&](int rho) {
        const int x0 = std::max(0, (bx - rho) * b), y0 = std::max(0, (by - rho) * b);
        const int x1 = std::min(size.width, (bx + rho + 1) * b), y1 = std::min(size.height, (by + rho + 1) * b);
        return cv::Rect(x0, y0, x1 - x0, y1 - y0);
      };
      const int rhos[3] = {0, 2, 6};
      for (int s = 0; s < 3; ++s) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(row[3 * s + c], naiveMean(ch.lab, win(rhos[s]), c), 1e-3);
        EXPECT_NEAR(row[11 + s], naiveMean(ch.gradient, win(rhos[s]), 0), 1e-3);
      }
      EXPECT_NEAR(row[9], naiveStd(ch.grey, win(0)), 1e-3);
      EXPECT_NEAR(row[10], naiveStd(ch.grey, win(2)), 1e-3);
      const cv::Rect r = win(0);
      EXPECT_FLOAT_EQ(row[14], (r.x + (r.width - 1) / 2.0f) / 37.0f);
      EXPECT_FLOAT_EQ(row[15], (r.y + (r.height - 1) / 2.0f) / 23.0f);
      if (by == 1 && bx == 2) EXPECT_EQ(row[16], 0.5f);  // NaN prior reads as "no value"
      else EXPECT_EQ(row[16], prior.at<float>(by, bx));
    }
  // Without a prior every block reads 0.5.
  const cv::Mat g = BlockFeatures::compute(bgr, b);
  for (int i = 0; i < g.rows; ++i) EXPECT_EQ(g.at<float>(i, 16), 0.5f);
}

TEST(AppearanceFeatures, GradientEnergyIsSobelMagnitudeOverEight) {
  const cv::Mat bgr = randomImage({12, 9}, 5);
  const BlockFeatures::Channels ch = BlockFeatures::channels(bgr);
  const cv::Mat& g = ch.grey;
  for (int y = 1; y + 1 < g.rows; ++y)
    for (int x = 1; x + 1 < g.cols; ++x) {
      const auto p = [&](int dx, int dy) { return static_cast<int>(g.at<unsigned char>(y + dy, x + dx)); };
      const int gx = p(1, -1) + 2 * p(1, 0) + p(1, 1) - p(-1, -1) - 2 * p(-1, 0) - p(-1, 1);
      const int gy = p(-1, 1) + 2 * p(0, 1) + p(1, 1) - p(-1, -1) - 2 * p(0, -1) - p(1, -1);
      const long e = std::min(255L, std::lrint((std::abs(gx) + std::abs(gy)) / 8.0));
      EXPECT_EQ(ch.gradient.at<unsigned char>(y, x), e) << x << "," << y;
    }
  // Borders included, it equals OpenCV's Sobel (BORDER_REFLECT_101) pipeline.
  cv::Mat gx, gy, sum, ref;
  cv::Sobel(g, gx, CV_16S, 1, 0, 3);
  cv::Sobel(g, gy, CV_16S, 0, 1, 3);
  cv::add(cv::abs(gx), cv::abs(gy), sum, cv::noArray(), CV_32S);
  sum.convertTo(ref, CV_8U, 1.0 / 8.0);
  EXPECT_EQ(cv::countNonZero(ref != ch.gradient), 0);
  // Over every rounding case (random 8-bit pixels reach all sums |gx| + |gy| mod 8).
  {
    const BlockFeatures::Channels big = BlockFeatures::channels(randomImage({160, 120}, 6));
    cv::Sobel(big.grey, gx, CV_16S, 1, 0, 3);
    cv::Sobel(big.grey, gy, CV_16S, 0, 1, 3);
    cv::add(cv::abs(gx), cv::abs(gy), sum, cv::noArray(), CV_32S);
    sum.convertTo(ref, CV_8U, 1.0 / 8.0);
    EXPECT_EQ(cv::countNonZero(ref != big.gradient), 0);
  }
  // A flat image has no gradient anywhere.
  const BlockFeatures::Channels flat = BlockFeatures::channels(cv::Mat(9, 12, CV_8UC3, cv::Scalar(40, 80, 120)));
  EXPECT_EQ(cv::countNonZero(flat.gradient), 0);
}

TEST(AppearanceFeatures, RejectsBadInput) {
  EXPECT_THROW(BlockFeatures::compute(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), 5), std::invalid_argument);
  EXPECT_THROW(BlockFeatures::compute(cv::Mat(10, 10, CV_8UC3, cv::Scalar(0)), 0), std::invalid_argument);
  EXPECT_THROW(BlockFeatures::compute(cv::Mat(10, 10, CV_8UC3, cv::Scalar(0)), 5, cv::Mat(3, 2, CV_32FC1, cv::Scalar(0))),
               std::invalid_argument);
}

TEST(AppearanceLabels, OnlyPaintedPixelsVote) {
  cv::Mat mask(10, 25, CV_8UC1, cv::Scalar(kUnannotated));
  mask(cv::Rect(0, 0, 5, 5)).setTo(kSafe);     // block (0,0): all safe
  mask(cv::Rect(5, 0, 5, 3)).setTo(kSafe);     // block (1,0): 15 of 25 painted, all safe
  mask(cv::Rect(10, 0, 4, 3)).setTo(kSafe);    // block (2,0): 12 of 25 painted: under half
  mask(cv::Rect(15, 0, 5, 5)).setTo(kSafe);    // block (3,0): 20 safe, 5 unsafe: 80% agree
  mask(cv::Rect(15, 4, 5, 1)).setTo(kUnsafe);
  mask(cv::Rect(20, 0, 5, 5)).setTo(kSafe);    // block (4,0): 23 safe, 2 unsafe: 92% agree
  mask.at<unsigned char>(0, 20) = kUnsafe;
  mask.at<unsigned char>(1, 20) = kUnsafe;
  mask(cv::Rect(0, 5, 5, 5)).setTo(kUnsafe);   // block (0,1): all unsafe
  const cv::Mat l = blockTrainingLabels(mask, 5);
  const unsigned char expected[2][5] = {{kSafe, kSafe, kUnannotated, kUnannotated, kSafe},
                                        {kUnsafe, kUnannotated, kUnannotated, kUnannotated, kUnannotated}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_EQ(l.at<unsigned char>(y, x), expected[y][x]) << x << "," << y;

  const BlockLabelCounts c = BlockLabelCounts::of(mask, 5, cv::Rect(0, 2, 25, 8));  // rows 2-9 only
  EXPECT_EQ(c.safe.at<int>(0, 0), 15);
  EXPECT_EQ(c.safe.at<int>(0, 3), 10);
  EXPECT_EQ(c.unsafe.at<int>(0, 3), 5);
  EXPECT_EQ(c.unsafe.at<int>(1, 0), 25);
  EXPECT_EQ(c.safe.at<int>(0, 4), 15);
  EXPECT_EQ(c.unsafe.at<int>(0, 4), 0);  // the two unsafe pixels are in rows 0-1
}

TEST(AppearanceAnnotation, ConfidenceIsThresholdedByTheGridRule) {
  cv::Mat c = (cv::Mat_<float>(1, 6) << 0.9f, 0.1f, 0.5f, 0.89f, 0.11f, std::nanf(""));
  const cv::Mat a = classifyConfidence(c, ThresholdRule(0.9));
  const unsigned char e1[6] = {kSafe, kUnsafe, kUnannotated, kUnannotated, kUnannotated, kUnannotated};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(a.at<unsigned char>(i), e1[i]) << i;
  const cv::Mat h = classifyConfidence(c, ThresholdRule(0.5));
  const unsigned char e2[6] = {kSafe, kUnsafe, kSafe, kSafe, kUnsafe, kUnannotated};  // 0.5 is safe at T = 0.5
  for (int i = 0; i < 6; ++i) EXPECT_EQ(h.at<unsigned char>(i), e2[i]) << i;
}

TEST(AppearanceAnnotation, ExpandBlocksClipsPartialBlocks) {
  const cv::Mat b = (cv::Mat_<unsigned char>(2, 3) << 1, 2, 3, 4, 5, 6);
  const cv::Mat e = expandBlocks(b, CellLayout{{7, 5}, 3});
  ASSERT_EQ(e.size(), cv::Size(7, 5));
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_EQ(e.at<unsigned char>(y, x), b.at<unsigned char>(y / 3, x / 3));
}

}  // namespace
}  // namespace digihead
