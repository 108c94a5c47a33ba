#include "annotate/representative_frame.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/progress.h"
#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "drive/frame_source.h"
#include "test_support.h"

using namespace digihead;

namespace {

/// A frame whose left `white` share of columns is white, the rest black (or all blue).
cv::Mat whiteShare(double white, cv::Size size = {8, 4}) {
  cv::Mat m(size, CV_8UC3, cv::Scalar(0, 0, 0));
  m.colRange(0, static_cast<int>(white * size.width)).setTo(cv::Scalar(255, 255, 255));
  return m;
}

cv::Mat blue(cv::Size size = {8, 4}) { return cv::Mat(size, CV_8UC3, cv::Scalar(255, 0, 0)); }

}  // namespace

TEST(AppearanceHistogram, CountsTheColoursOfTheRegionOfInterestOnly) {
  cv::Mat img(2, 4, CV_8UC3, cv::Scalar(0, 0, 255));  // top row red: outside the lower half
  img.row(1).setTo(cv::Scalar(0, 0, 0));
  img.at<cv::Vec3b>(1, 3) = {255, 255, 255};
  img.at<cv::Vec3b>(1, 2) = {40, 100, 31};  // bins 1, 3, 0 of 8
  const cv::Mat h = appearanceHistogram(img, RegionOfInterest{});
  ASSERT_EQ(h.size(), cv::Size(512, 1));
  ASSERT_EQ(h.type(), CV_32F);
  EXPECT_FLOAT_EQ(h.at<float>(0), 0.5f);                    // two black pixels of four
  EXPECT_FLOAT_EQ(h.at<float>(511), 0.25f);                 // white
  EXPECT_FLOAT_EQ(h.at<float>((1 * 8 + 3) * 8 + 0), 0.25f);  // (40, 100, 31)
  EXPECT_FLOAT_EQ(h.at<float>(7), 0.0f);                    // red is above the region
  EXPECT_DOUBLE_EQ(cv::sum(h)[0], 1.0);
}

TEST(MedoidIndex, IsTheHistogramNearestToAllTheOthers) {
  auto h = [](float a, float b, float c) { return cv::Mat(cv::Mat_<float>({1, 3}, {a, b, c})); };
  // L1 distances: 0–1: 1, 0–2: 2, 0–3: 2, 1–2: 1, 1–3: 2, 2–3: 2. Sums 5, 4, 5, 6.
  EXPECT_EQ(medoidIndex({h(1, 0, 0), h(0.5f, 0.5f, 0), h(0, 1, 0), h(0, 0, 1)}), 1u);
  EXPECT_EQ(medoidIndex({h(0, 0, 1), h(1, 0, 0)}), 0u);  // a tie: the lowest index
  EXPECT_THROW(medoidIndex({}), std::invalid_argument);
}

TEST(RepresentativeFrame, IsTheAppearanceMedoidOfTheCandidatesAndSkipsUnreadableFrames) {
  test::TempDir dir;
  const std::filesystem::path d = dir / "d";
  test::writeImageDrive(d, 0, 7, {8, 4});
  // White shares 0.5, 0, 0.25, blue, 0.75, 1 (the middle candidate is the blue one): L1
  // distance 2·|difference| between two black-and-white frames, 2 to the blue one.
  // Sums: frame 0: 1 + 0.5 + 2 + 0.5 + 1 = 5, the least.
  const cv::Mat frames[] = {whiteShare(0.5), whiteShare(0), whiteShare(0.25), blue(), whiteShare(0.75), whiteShare(1)};
  for (int f = 0; f < 6; ++f) cv::imwrite((d / "frames" / frameFileName(f, "png")).string(), frames[f]);
  const Drive drive = Drive::open(d);
  const std::unique_ptr<FrameSource> src = drive.openFrames();
  RegionOfInterest all;
  all.top = 0;
  EXPECT_EQ(representativeFrame(*src, {0, 1, 2, 3, 4, 5}, all, 500, {}), 0);
  EXPECT_EQ(representativeFrame(*src, {1, 2, 3, 4, 5}, all, 500, {}), 2);  // shares 0, 0.25, blue, 0.75, 1: 0.25 and 0.75 tie
  // At most three compared: the middle of each third (frames 1, 3, 5: all 4 apart), the first of them.
  EXPECT_EQ(representativeFrame(*src, {0, 1, 2, 3, 4, 5}, all, 3, {}), 1);
  // An unreadable frame is left out; none readable is an error.
  test::truncateFile(d / "frames" / frameFileName(6, "png"), 0.1);
  EXPECT_EQ(representativeFrame(*src, {6, 1, 4, 5}, all, 500, {}), 4);
  EXPECT_THROW(representativeFrame(*src, {6}, all, 500, {}), std::invalid_argument);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(representativeFrame(*src, {0, 1}, all, 500, {{}, stop.get_token()}), JobCancelled);
}
