// The feature sets of the ablation (issue 24): parsing, and every new
// column against a plain pixel-loop computation.
#include "appearance/feature_set.h"

#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "appearance/block_features.h"

namespace digihead {
namespace {

using C = FeatureColumn;

TEST(FeatureSet, PresetsAndGroupsParse) {
  EXPECT_EQ(FeatureSet::parse("classic"), FeatureSet::classic());
  EXPECT_EQ(FeatureSet::classic().size(), BlockFeatures::kCount);
  EXPECT_EQ(FeatureSet::parse("plain").names(),
            (std::vector<std::string>{"Lc", "ac", "bc", "L0", "a0", "b0", "L1", "a1", "b1", "L_std0", "L_std1", "x", "y", "prior"}));
  EXPECT_EQ(FeatureSet::parse("full").size(), static_cast<int>(C::Count));
  EXPECT_EQ(FeatureSet::rich(), FeatureSet::parse("full-position"));
  // A composed set is in column order, whatever the order written.
  EXPECT_EQ(FeatureSet::parse("orientation+colour").names(),
            (std::vector<std::string>{"L0", "a0", "b0", "gradx0", "grady0", "gradx2", "grady2"}));
  EXPECT_EQ(FeatureSet::parse("classic-prior").size(), 16);
  EXPECT_FALSE(FeatureSet::parse("classic-prior").contains(C::Prior));
  EXPECT_EQ(FeatureSet::parse("plain+texture").indexOf(C::Grad6), 5);  // L0 a0 b0 grad0 grad2 grad6 …
  EXPECT_EQ(FeatureSet::parse("colour+colour").size(), 3);
}

TEST(FeatureSet, BadSpecsNameThePart) {
  try {
    FeatureSet::parse("plain+colour_wid");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'colour_wid'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FeatureSet::parse(""), std::invalid_argument);
  EXPECT_THROW(FeatureSet::parse("plain+"), std::invalid_argument);
  EXPECT_THROW(FeatureSet::parse("prior-prior"), std::invalid_argument);  // empty result
  EXPECT_THROW(FeatureSet::fromNames({"L0", "nope"}), std::invalid_argument);
  EXPECT_EQ(FeatureSet::fromNames(FeatureSet::parse("plain").names()), FeatureSet::parse("plain"));
}

cv::Mat randomImage(cv::Size size, unsigned seed) {
  cv::Mat m(size, CV_8UC3);
  std::mt19937 rng(seed);
  for (auto it = m.begin<cv::Vec3b>(); it != m.end<cv::Vec3b>(); ++it)
    *it = cv::Vec3b(static_cast<unsigned char>(rng() % 256), static_cast<unsigned char>(rng() % 256),
                    static_cast<unsigned char>(rng() % 256));
  return m;
}

double meanOf(const cv::Mat& img, const cv::Rect& r, int channel) {
  double s = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) s += img.ptr<unsigned char>(y)[x * img.channels() + channel];
  return s / r.area();
}
double stdOf(const cv::Mat& img, const cv::Rect& r, int channel) {
  const double m = meanOf(img, r, channel);
  double q = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const double d = img.ptr<unsigned char>(y)[x * img.channels() + channel] - m;
      q += d * d;
    }
  return std::sqrt(q / r.area());
}

TEST(FeatureSet, ClassicColumnsAreBitForBitTheOriginalFeatures) {
  const cv::Mat bgr = randomImage({53, 41}, 11);
  const CellLayout layout{bgr.size(), 5};
  cv::Mat prior(layout.rows(), layout.cols(), CV_32FC1, cv::Scalar(0.25));
  const cv::Mat a = BlockFeatures::compute(bgr, 5, prior);
  const cv::Mat b = BlockFeatures::compute(bgr, 5, prior, FeatureSet::classic());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data, b.data, a.total() * a.elemSize()), 0);
  // Any set's columns are the full set's same columns.
  const cv::Mat full = BlockFeatures::compute(bgr, 5, prior, FeatureSet::parse("full"));
  const FeatureSet plain = FeatureSet::parse("plain");
  const cv::Mat p = BlockFeatures::compute(bgr, 5, prior, plain);
  for (int j = 0; j < plain.size(); ++j) {
    const int k = static_cast<int>(plain.columns()[static_cast<std::size_t>(j)]);
    for (int i = 0; i < p.rows; ++i) ASSERT_EQ(p.at<float>(i, j), full.at<float>(i, k)) << plain.names()[static_cast<std::size_t>(j)];
  }
}

TEST(FeatureSet, NewColumnsMatchAPlainComputation) {
  const cv::Size size(37, 23);  // partial last column and row
  const cv::Mat bgr = randomImage(size, 7);
  const int b = 5;
  const CellLayout layout{size, b};
  const FeatureSet set = FeatureSet::parse("colour_fine+lstd+orientation+texture");
  const cv::Mat f = BlockFeatures::compute(bgr, b, {}, set);
  const BlockFeatures::Channels ch = BlockFeatures::channels(bgr);
  cv::Mat gx, gy;
  BlockFeatures::orientation(ch.grey, gx, gy);
  for (int by = 0; by < layout.rows(); ++by)
    for (int bx = 0; bx < layout.cols(); ++bx) {
      const float* row = f.ptr<float>(by * layout.cols() + bx);
      const auto at = [&](C c) { return row[set.indexOf(c)]; };
      const cv::Rect r = BlockFeatures::window(layout, bx, by, 0), r1 = BlockFeatures::window(layout, bx, by, 1),
                     r2 = BlockFeatures::window(layout, bx, by, 2);
      const cv::Vec3b centre = ch.lab.at<cv::Vec3b>(r.y + (r.height - 1) / 2, r.x + (r.width - 1) / 2);
      EXPECT_EQ(at(C::Lc), centre[0]);
      EXPECT_EQ(at(C::Ac), centre[1]);
      EXPECT_EQ(at(C::Bc), centre[2]);
      EXPECT_NEAR(at(C::L1), meanOf(ch.lab, r1, 0), 1e-3);
      EXPECT_NEAR(at(C::A1), meanOf(ch.lab, r1, 1), 1e-3);
      EXPECT_NEAR(at(C::B1), meanOf(ch.lab, r1, 2), 1e-3);
      EXPECT_NEAR(at(C::LStd0), stdOf(ch.lab, r, 0), 1e-3);
      EXPECT_NEAR(at(C::LStd1), stdOf(ch.lab, r1, 0), 1e-3);
      EXPECT_NEAR(at(C::Grad1), meanOf(ch.gradient, r1, 0), 1e-3);
      EXPECT_NEAR(at(C::GradX0), meanOf(gx, r, 0), 1e-3);
      EXPECT_NEAR(at(C::GradY0), meanOf(gy, r, 0), 1e-3);
      EXPECT_NEAR(at(C::GradX2), meanOf(gx, r2, 0), 1e-3);
      EXPECT_NEAR(at(C::GradY2), meanOf(gy, r2, 0), 1e-3);
    }
}

TEST(FeatureSet, OrientationSeparatesVerticalFromHorizontalEdges) {
  // A vertical edge (dark left, bright right): all energy in |Sobel_x|.
  cv::Mat grey(6, 8, CV_8UC1, cv::Scalar(0));
  grey(cv::Rect(4, 0, 4, 6)).setTo(100);
  cv::Mat gx, gy;
  BlockFeatures::orientation(grey, gx, gy);
  // At x = 3 and 4 the 3×3 Sobel spans the step: 4·100 / 4 = 100.
  for (int y = 0; y < 6; ++y) {
    EXPECT_EQ(gx.at<unsigned char>(y, 3), 100);
    EXPECT_EQ(gx.at<unsigned char>(y, 4), 100);
    EXPECT_EQ(gx.at<unsigned char>(y, 1), 0);
  }
  EXPECT_EQ(cv::countNonZero(gy), 0);
  // Saturation: |gx| = 4·255 = 1020 reads 255.
  grey(cv::Rect(4, 0, 4, 6)).setTo(255);
  BlockFeatures::orientation(grey, gx, gy);
  EXPECT_EQ(gx.at<unsigned char>(2, 3), 255);
}

}  // namespace
}  // namespace digihead
