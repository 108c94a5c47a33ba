#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "movement/klt_detector.h"
#include "movement/movement_detector.h"
#include "movement_test_images.h"

using namespace digihead;

namespace {

// A forward camera 1.2 m above a textured ground plane, pitched down so that
// the image centre looks at the ground 12 m ahead, with a far background
// (at infinity) above `boundaryRow` of frame t−lag. Between the frames the
// camera yaws by `yawDeg` and moves `forwardM` along its chord, as a car in a
// bend (1.5 m: 16 km/h over the default lag of 1/3 s). Frame t−lag is a textured canvas; frame
// t is made from it with the exact plane-induced homographies, so the truth
// is known in closed form.
struct BendScene {
  cv::Size size{640, 480};
  double f = 554.3;  // 60° horizontal field of view
  cv::Point2d c{319.5, 239.5};
  double pitch = std::atan2(1.2, 12.0);
  double height = 1.2;
  cv::Matx33d K() const { return {f, 0, c.x, 0, f, c.y, 0, 0, 1}; }
  // The world's down direction in camera coordinates (x right, y down, z forward).
  cv::Vec3d down() const { return {0, std::cos(pitch), std::sin(pitch)}; }

  cv::Matx33d rotation(double yawDeg) const {
    cv::Mat R;
    cv::Rodrigues(cv::Mat(down() * (yawDeg * CV_PI / 180)), R);
    return cv::Matx33d(R);
  }
  // Homographies from frame t−lag to frame t: of the ground plane, and at infinity.
  void homographies(double yawDeg, double forwardM, cv::Matx33d& ground, cv::Matx33d& infinity) const {
    const cv::Matx33d R = rotation(yawDeg);
    const cv::Vec3d ahead(0, -std::sin(pitch), std::cos(pitch));  // level, forward
    const cv::Vec3d centre2 = rotation(yawDeg / 2) * ahead * forwardM;  // camera 2 in camera 1's frame
    const cv::Vec3d t = -(R * centre2);
    const cv::Vec3d n = down();
    ground = K() * (R + t * n.t() * (1.0 / height)) * K().inv();
    infinity = K() * R * K().inv();
  }
  int horizonRow() const { return static_cast<int>(c.y - f * std::tan(pitch)); }  // ≈ 206
  static cv::Point2d apply(const cv::Matx33d& H, cv::Point2d p) {
    const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1);
    return {q[0] / q[2], q[1] / q[2]};
  }
  // Frame t: each pixel takes the ground or the background of frame t−lag,
  // whichever region of frame t−lag its pre-image falls in.
  cv::Mat later(const cv::Mat& earlier, const cv::Matx33d& ground, const cv::Matx33d& infinity, int boundaryRow) const {
    cv::Mat g, b;
    cv::warpPerspective(earlier, g, cv::Mat(ground), size, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    cv::warpPerspective(earlier, b, cv::Mat(infinity), size, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    const cv::Matx33d gi = ground.inv();
    cv::Mat out = b.clone();
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const cv::Point2d p = apply(gi, {double(x), double(y)});
        if (p.y > boundaryRow) out.at<cv::Vec3b>(y, x) = g.at<cv::Vec3b>(y, x);
      }
    return out;
  }
};

// A bend's homographies with the centre's true shift (its ground point) and
// the shift of the rotation alone.
struct Bend {
  cv::Matx33d ground, infinity;
  double truth = 0, rotationOnly = 0;
};
Bend bend(const BendScene& s, double yawDeg, double forwardM) {
  Bend b;
  s.homographies(yawDeg, forwardM, b.ground, b.infinity);
  b.truth = BendScene::apply(b.ground, s.c).x - s.c.x;
  b.rotationOnly = BendScene::apply(b.infinity, s.c).x - s.c.x;
  return b;
}

MovementDetectorOptions kltOptions(const BendScene& s) {
  MovementDetectorOptions o;  // full-resolution colour frames: inputScale 1
  o.focalPx = s.f;
  return o;
}

// The posed klt estimate from `earlier` to the frame after the bend (ground from the horizon down).
MovementEstimate posedKltAcross(const BendScene& s, const Bend& b, const cv::Mat& earlier) {
  return createMovementDetector("klt", kltOptions(s))->estimate(earlier, s.later(earlier, b.ground, b.infinity, s.horizonRow()));
}

}  // namespace

// The centre looks at the road 12 m ahead: its content moves by the rotation
// plus the parallax of a point that near. The pose step recovers that from
// the ground tracks; the rotation alone is several pixels off.
TEST(KltPose, CentreOnTheNearGroundMovesWithItsParallax) {
  const BendScene s;
  for (const double yaw : {-3.0, 3.0}) {
    const Bend b = bend(s, yaw, 1.5);
    ASSERT_GT(std::abs(b.truth - b.rotationOnly), 2.0) << "the scene must have parallax at the centre";
    const MovementEstimate e = posedKltAcross(s, b, test::texturedCanvas(s.size, 7));
    ASSERT_TRUE(e.valid());
    EXPECT_NEAR(e.shiftX, b.truth, 1.0) << "yaw " << yaw << ", rotation alone " << b.rotationOnly;
  }
}

// The same motion with the centre on the far background (the ground starts
// 60 px below it): the centre moves by the rotation alone, though the near
// ground below still fixes the pose.
TEST(KltPose, CentreOnTheFarBackgroundMovesWithTheRotation) {
  const BendScene s;
  cv::Matx33d ground, infinity;
  s.homographies(-3.0, 6.0, ground, infinity);
  const double rotationOnly = BendScene::apply(infinity, s.c).x - s.c.x;
  const double groundShift = BendScene::apply(ground, s.c).x - s.c.x;
  ASSERT_GT(std::abs(groundShift - rotationOnly), 4.0);
  const cv::Mat earlier = test::texturedCanvas(s.size, 8);
  const cv::Mat later = s.later(earlier, ground, infinity, static_cast<int>(s.c.y) + 100);
  const MovementEstimate e = createMovementDetector("klt", kltOptions(s))->estimate(earlier, later);
  ASSERT_TRUE(e.valid());
  EXPECT_NEAR(e.shiftX, rotationOnly, 1.0) << "the near ground's shift would be " << groundShift;
}

// Without a focal length there is no pose: the consensus of step 4 stands,
// which on this scene is the rotation (the ground below weighs less).
TEST(KltPose, WithoutAFocalLengthTheConsensusStands) {
  const BendScene s;
  cv::Matx33d ground, infinity;
  s.homographies(2.0, 6.0, ground, infinity);
  const cv::Mat earlier = test::texturedCanvas(s.size, 9);
  const cv::Mat later = s.later(earlier, ground, infinity, static_cast<int>(s.c.y) + 100);
  const MovementEstimate withF = createMovementDetector("klt", kltOptions(s))->estimate(earlier, later);
  const MovementEstimate without = createMovementDetector("klt", MovementDetectorOptions{})->estimate(earlier, later);
  ASSERT_TRUE(withF.valid());
  ASSERT_TRUE(without.valid());
  EXPECT_NEAR(without.shiftX, BendScene::apply(infinity, s.c).x - s.c.x, 1.5);
  EXPECT_NE(without.shiftX, withF.shiftX);
}

// The mountain drives' case (docs/movement.md): the road just below the
// centre gives no tracks (here it is blank), so what is tracked near the
// centre is the road further ahead, between the horizon and the centre row,
// and the far background above it. The mean inverse depth of those tracks is
// about half the road's at the centre; the road's plane through them, read
// at the centre, is not.
TEST(KltPose, CentreOnTheRoadWhoseNearPartIsUntracked) {
  const BendScene s;
  for (const double yaw : {-3.0, 3.0}) {
    const Bend b = bend(s, yaw, 1.5);
    ASSERT_GT(std::abs(b.truth - b.rotationOnly), 2.0);
    cv::Mat earlier = test::texturedCanvas(s.size, 11);
    // Blank road from 4 rows below the centre down: no corners there.
    earlier(cv::Rect(0, static_cast<int>(s.c.y) + 4, s.size.width, s.size.height - static_cast<int>(s.c.y) - 4))
        .setTo(cv::Scalar::all(128));
    const MovementEstimate e = posedKltAcross(s, b, earlier);
    ASSERT_TRUE(e.valid());
    EXPECT_NEAR(e.shiftX, b.truth, 0.5) << "yaw " << yaw << ", rotation alone " << b.rotationOnly;
  }
}

// The estimate says how much of its shift is the rotation's (what
// MovementCalibration scales apart from the parallax); without a pose there
// is no such part.
TEST(KltPose, ReportsTheRotationPartOfItsShift) {
  const BendScene s;
  const Bend b = bend(s, 3.0, 1.5);
  const cv::Mat earlier = test::texturedCanvas(s.size, 7);
  const cv::Mat later = s.later(earlier, b.ground, b.infinity, s.horizonRow());
  const MovementEstimate e = createMovementDetector("klt", kltOptions(s))->estimate(earlier, later);
  ASSERT_TRUE(e.valid());
  ASSERT_GT(std::abs(b.truth - b.rotationOnly), 2.0);
  EXPECT_NEAR(e.rotationShiftX, b.rotationOnly, 0.5);
  EXPECT_NEAR(e.shiftX - e.rotationShiftX, b.truth - b.rotationOnly, 1.0);
  const MovementEstimate noPose = createMovementDetector("klt", MovementDetectorOptions{})->estimate(earlier, later);
  ASSERT_TRUE(noPose.valid());
  EXPECT_TRUE(std::isnan(noPose.rotationShiftX));
}

// kNoPose says the pose was sought and not found, so fusion can take the
// accelerometer there: the same bend posed (no flag), a view of the far
// background only (no translation to fix a pose: flagged), and no focal length
// (no pose sought: not flagged).
TEST(KltPose, FlagsAPairWhosePoseItCouldNotFix) {
  const BendScene s;
  const Bend b = bend(s, 3.0, 1.5);
  const cv::Mat earlier = test::texturedCanvas(s.size, 7);
  const auto klt = createMovementDetector("klt", kltOptions(s));
  const MovementEstimate posed = klt->estimate(earlier, s.later(earlier, b.ground, b.infinity, s.horizonRow()));
  ASSERT_TRUE(posed.valid());
  EXPECT_FALSE(std::isnan(posed.rotationShiftX));
  EXPECT_EQ(posed.flags & kNoPose, 0u);

  // Everything at infinity: a pure rotation, whose translation nothing fixes.
  const cv::Mat farOnly = s.later(earlier, b.infinity, b.infinity, s.size.height);
  const MovementEstimate unposed = klt->estimate(earlier, farOnly);
  ASSERT_TRUE(unposed.valid());
  EXPECT_TRUE(std::isnan(unposed.rotationShiftX));
  EXPECT_NE(unposed.flags & kNoPose, 0u);
  EXPECT_NEAR(unposed.shiftX, b.rotationOnly, 1.0);  // the consensus is still the rotation here

  const MovementEstimate noFocal = createMovementDetector("klt", MovementDetectorOptions{})->estimate(earlier, farOnly);
  ASSERT_TRUE(noFocal.valid());
  EXPECT_EQ(noFocal.flags & kNoPose, 0u);
}
