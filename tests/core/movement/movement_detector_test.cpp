#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "movement/klt_detector.h"
#include "movement/movement_detector.h"
#include "movement/thesis_point_detector.h"
#include "movement_test_images.h"

using namespace digihead;
using digihead::test::texturedCanvas;
using digihead::test::window;

namespace {

const cv::Size kFrame(320, 240);

struct ShiftCase {
  std::string method;
  int shift;  // px: later(x) = earlier(x − shift), so the centre content moves right by `shift`
  bool color;
};

void PrintTo(const ShiftCase& c, std::ostream* os) { *os << c.method << " shift " << c.shift << (c.color ? " colour" : " grey"); }

class PureShift : public ::testing::TestWithParam<ShiftCase> {};

}  // namespace

TEST_P(PureShift, DetectedWithinHalfAPixel) {
  const ShiftCase p = GetParam();
  const cv::Mat canvas = texturedCanvas({kFrame.width + 200, kFrame.height + 20}, 7, p.color);
  const int x0 = 100;
  const cv::Mat earlier = window(canvas, x0, kFrame), later = window(canvas, x0 - p.shift, kFrame);
  const auto det = createMovementDetector(p.method, MovementDetectorOptions{});
  const MovementEstimate e = det->estimate(earlier, later);
  ASSERT_TRUE(e.valid()) << "flags " << e.flags;
  EXPECT_NEAR(e.shiftX, p.shift, 0.5);
  EXPECT_NEAR(e.shiftY, 0, 0.5);
  EXPECT_GT(e.inliers, 10);
  EXPECT_GT(e.confidence, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Methods, PureShift,
                         ::testing::Values(ShiftCase{"thesis", 0, true}, ShiftCase{"thesis", 7, true},
                                           ShiftCase{"thesis", -23, false}, ShiftCase{"klt", 0, false},
                                           ShiftCase{"klt", 7, true}, ShiftCase{"klt", -23, false},
                                           // a quarter of the frame width: the coarse-to-fine start
                                           ShiftCase{"klt", 80, false}, ShiftCase{"klt", -80, true}));

TEST(MovementDetector, InputScaleReportsFullResolutionPixels) {
  const cv::Mat canvas = texturedCanvas({kFrame.width + 200, kFrame.height + 20}, 11, false);
  const cv::Mat earlier = window(canvas, 100, kFrame), later = window(canvas, 100 - 9, kFrame);
  MovementDetectorOptions o;
  o.inputScale = 2;  // as if these were GrayHalf frames of a 640-px drive
  for (const auto& name : movementDetectorNames()) {
    const MovementEstimate e = createMovementDetector(name, o)->estimate(earlier, later);
    ASSERT_TRUE(e.valid()) << name;
    EXPECT_NEAR(e.shiftX, 18, 1.0) << name;
  }
}

TEST(MovementDetector, UniformFrameIsFlaggedNotGuessed) {
  cv::Mat flat(kFrame, CV_8UC3, cv::Scalar(90, 140, 60));
  cv::Mat noisy = flat.clone();
  cv::RNG rng(3);
  cv::Mat n(kFrame, CV_8UC3);
  rng.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(1.0));
  noisy += n;  // sensor noise of ±1 grey level must not make texture
  for (const auto& name : movementDetectorNames()) {
    const auto det = createMovementDetector(name, {});
    for (const cv::Mat* later : {&flat, &noisy}) {
      const MovementEstimate e = det->estimate(flat, *later);
      EXPECT_FALSE(e.valid()) << name;
      EXPECT_TRUE(e.flags & kUniformTexture) << name << " flags " << e.flags;
      EXPECT_TRUE(e.flags & kNoEstimate) << name;
    }
  }
}

TEST(MovementDetector, GlareIsFlagged) {
  const cv::Mat canvas = texturedCanvas({kFrame.width + 200, kFrame.height + 20}, 5, true);
  cv::Mat earlier = window(canvas, 100, kFrame), later = window(canvas, 95, kFrame);
  cv::rectangle(later, cv::Rect(0, 0, kFrame.width / 2, kFrame.height * 2 / 3), cv::Scalar::all(255), cv::FILLED);
  for (const auto& name : movementDetectorNames())
    EXPECT_TRUE(createMovementDetector(name, {})->estimate(earlier, later).flags & kGlare) << name;
}

TEST(MovementDetector, UnknownNameAndBadPairsThrow) {
  EXPECT_THROW(createMovementDetector("sift", {}), std::invalid_argument);
  const auto det = createMovementDetector("klt", {});
  EXPECT_THROW(det->estimate(cv::Mat(), cv::Mat()), std::invalid_argument);
  EXPECT_THROW(det->estimate(cv::Mat(kFrame, CV_8UC1), cv::Mat(kFrame, CV_8UC3)), std::invalid_argument);
}

TEST(MovementDetector, PreparedFramesGiveDetectAndCheckTheirUse) {
  const cv::Mat canvas = texturedCanvas({kFrame.width + 200, kFrame.height + 20}, 13, true);
  const cv::Mat a = window(canvas, 100, kFrame), b = window(canvas, 88, kFrame);
  for (const auto& name : movementDetectorNames()) {
    const auto det = createMovementDetector(name, {});
    const auto pa = det->prepare(a), pb = det->prepare(b);  // both roles
    const MovementDetection direct = det->detect(a, b), prepared = det->detectPrepared(*pa, *pb);
    EXPECT_EQ(direct.estimate.shiftX, prepared.estimate.shiftX) << name;
    EXPECT_EQ(direct.estimate.shiftY, prepared.estimate.shiftY) << name;
    EXPECT_EQ(direct.estimate.confidence, prepared.estimate.confidence) << name;
    EXPECT_EQ(direct.estimate.inliers, prepared.estimate.inliers) << name;
    ASSERT_EQ(direct.vectors.size(), prepared.vectors.size()) << name;
    for (std::size_t i = 0; i < direct.vectors.size(); ++i) EXPECT_EQ(direct.vectors[i].to, prepared.vectors[i].to) << name;
    // The same frame prepared once serves in both roles.
    EXPECT_EQ(det->estimatePrepared(*pb, *pa).shiftX, det->estimate(b, a).shiftX) << name;
    EXPECT_THROW(det->prepare(cv::Mat()), std::invalid_argument) << name;
  }
  const auto klt = createMovementDetector("klt", {}), thesis = createMovementDetector("thesis", {});
  const auto earlierOnly = klt->prepare(a, kAsEarlier), laterOnly = klt->prepare(b, kAsLater);
  EXPECT_TRUE(klt->estimatePrepared(*earlierOnly, *laterOnly).valid());
  EXPECT_THROW(klt->detectPrepared(*laterOnly, *earlierOnly), std::invalid_argument);  // roles swapped
  EXPECT_THROW(klt->detectPrepared(*thesis->prepare(a), *laterOnly), std::invalid_argument);  // another detector's
  cv::Mat small;
  cv::resize(b, small, {160, 120});
  EXPECT_THROW(klt->detectPrepared(*earlierOnly, *klt->prepare(small)), std::invalid_argument);  // sizes differ
}

TEST(MovementDetector, IsAPureFunctionOfThePair) {
  const cv::Mat canvas = texturedCanvas({kFrame.width + 200, kFrame.height + 20}, 13, true);
  const cv::Mat a = window(canvas, 100, kFrame), b = window(canvas, 88, kFrame), c = window(canvas, 140, kFrame);
  for (const auto& name : movementDetectorNames()) {
    const auto det = createMovementDetector(name, {});
    const MovementEstimate first = det->estimate(a, b);
    det->estimate(b, c);  // something else in between must not matter
    const MovementEstimate again = det->estimate(a, b);
    EXPECT_EQ(first.shiftX, again.shiftX) << name;
    EXPECT_EQ(first.inliers, again.inliers) << name;
  }
}

TEST(ThesisPointDetector, VectorsAreExposedWithInliersAndOutliers) {
  const cv::Mat canvas = texturedCanvas({kFrame.width + 200, kFrame.height + 20}, 17, true);
  const cv::Mat earlier = window(canvas, 100, kFrame);
  cv::Mat later = window(canvas, 90, kFrame);
  // A block moving the other way (an oncoming car): its vectors are outliers.
  const cv::Mat car = texturedCanvas({60, 50}, 99, true);
  car.copyTo(earlier(cv::Rect(80, 150, 60, 50)));
  car.copyTo(later(cv::Rect(50, 150, 60, 50)));
  const MovementDetection d = createMovementDetector("thesis", {})->detect(earlier, later);
  ASSERT_TRUE(d.estimate.valid());
  EXPECT_NEAR(d.estimate.shiftX, 10, 0.5);
  ASSERT_EQ(static_cast<int>(d.vectors.size()), d.estimate.points);
  int kept = 0, carRejected = 0;
  for (const auto& v : d.vectors) {
    kept += v.inlier;
    if (!v.inlier && std::abs(v.shift().x + 30) < 0.5) ++carRejected;
  }
  EXPECT_EQ(kept, d.estimate.inliers);
  EXPECT_GT(carRejected, 0);
}

TEST(KltDetector, ParallaxGivesTheFarBackgroundShift) {
  // Far background (upper two thirds) pans 6 px right; a near textured
  // object filling the lower third moves 20 px the other way (parallax).
  const cv::Mat far = texturedCanvas({kFrame.width + 200, kFrame.height + 20}, 21, false);
  const cv::Mat nearObj = texturedCanvas({kFrame.width + 200, kFrame.height / 3}, 22, false);
  cv::Mat earlier = window(far, 100, kFrame), later = window(far, 94, kFrame);
  const cv::Rect low(0, kFrame.height - kFrame.height / 3, kFrame.width, kFrame.height / 3);
  nearObj(cv::Rect(100, 0, kFrame.width, low.height)).copyTo(earlier(low));
  nearObj(cv::Rect(120, 0, kFrame.width, low.height)).copyTo(later(low));
  const MovementDetection d = createMovementDetector("klt", {})->detect(earlier, later);
  ASSERT_TRUE(d.estimate.valid());
  EXPECT_NEAR(d.estimate.shiftX, 6, 0.5);
  int nearTracked = 0;
  for (const auto& v : d.vectors)
    if (v.from.y > low.y + 8 && std::abs(v.shift().x + 20) < 1) {
      ++nearTracked;
      EXPECT_FALSE(v.inlier);
    }
  EXPECT_GT(nearTracked, 5);  // the near object was tracked, and outvoted
}
