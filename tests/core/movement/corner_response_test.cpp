#include "movement/corner_response.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "movement_test_images.h"

namespace digihead {
namespace {

// Largest difference from OpenCV's cornerMinEigenVal, relative to the image's
// strongest response.
double worstRelativeDifference(const cv::Mat& grey) {
  cv::Mat mine, theirs;
  const float maxVal = minEigenvalueResponse(grey, mine);
  cv::cornerMinEigenVal(grey, theirs, 3);
  double theirMax = 0;
  cv::minMaxLoc(theirs, nullptr, &theirMax);
  EXPECT_NEAR(maxVal, theirMax, 1e-6 * theirMax);
  return cv::norm(mine, theirs, cv::NORM_INF) / std::max(theirMax, 1e-30);
}

TEST(CornerResponse, MatchesOpenCvOnTexture) {
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(97, 61), cv::Size(3, 3), cv::Size(2, 2), cv::Size(5, 2)}) {
    const cv::Mat grey = test::texturedCanvas(size, 11, false);
    EXPECT_LT(worstRelativeDifference(grey), 2e-6) << size;
  }
}

TEST(CornerResponse, MatchesOpenCvOnNoiseAndSaturation) {
  cv::Mat noise(120, 160, CV_8UC1);
  cv::RNG(5).fill(noise, cv::RNG::UNIFORM, 0, 256);
  EXPECT_LT(worstRelativeDifference(noise), 2e-6);
  // Extreme gradients: a checkerboard of 0 and 255 (|g| = 1020 at the corners).
  cv::Mat board(64, 64, CV_8UC1);
  for (int y = 0; y < board.rows; ++y)
    for (int x = 0; x < board.cols; ++x) board.at<unsigned char>(y, x) = ((x / 4 + y / 4) % 2) ? 255 : 0;
  EXPECT_LT(worstRelativeDifference(board), 2e-6);
}

TEST(CornerResponse, StraightEdgeIsNotACorner) {
  // A vertical step: all gradient is horizontal, so the smaller eigenvalue is exactly 0.
  cv::Mat step(20, 20, CV_8UC1, cv::Scalar(0));
  step.colRange(10, 20).setTo(200);
  cv::Mat eig;
  EXPECT_GT(minEigenvalueResponse(step, eig), -1.0f);
  EXPECT_EQ(cv::countNonZero(eig != 0), 0);
}

TEST(CornerResponse, SingleBrightPixelByHand) {
  // One pixel of 255 at the centre of a 5×5 image. Around it the Sobel
  // gradients are gx = −dx·w(dy)·255 and gy = −dy·w(dx)·255 (w = 1, 2, 1 at
  // offsets −1, 0, 1), so the 3×3 sums at the centre are
  // A = Σgx² = 255²·2·(1 + 4 + 1) = 780,300 = C and B = Σgx·gy = 0:
  // both eigenvalues are A.
  cv::Mat img(5, 5, CV_8UC1, cv::Scalar(0));
  img.at<unsigned char>(2, 2) = 255;
  cv::Mat eig;
  minEigenvalueResponse(img, eig);
  const double scale = 1.0 / (4.0 * 3.0 * 255.0);
  EXPECT_EQ(eig.at<float>(2, 2), static_cast<float>(780300.0 * scale * scale));
}

TEST(CornerResponse, TransposeGivesTheTransposedResponseExactly) {
  // Integer products and sums: the response of the transposed image is the
  // transposed response, bit for bit.
  const cv::Mat grey = test::texturedCanvas(cv::Size(90, 70), 3, false);
  cv::Mat a, b, t;
  minEigenvalueResponse(grey, a);
  cv::transpose(grey, t);
  minEigenvalueResponse(t, b);
  cv::transpose(b, b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(CornerResponse, RejectsWrongInput) {
  cv::Mat eig;
  EXPECT_THROW(minEigenvalueResponse(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0)), eig), std::invalid_argument);
  EXPECT_THROW(minEigenvalueResponse(cv::Mat(1, 10, CV_8UC1, cv::Scalar(0)), eig), std::invalid_argument);
}

}  // namespace
}  // namespace digihead
