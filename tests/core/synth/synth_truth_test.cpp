#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "synth/frame_renderer.h"
#include "synth/truth_movement.h"
#include "synth_test_scene.h"

using namespace digihead;
using digihead::test::handPose;
using digihead::test::makeWorld;

namespace {
const cv::Size kSize(320, 240);
}

TEST(SynthTruth, IdenticalPosesGiveTheImageCentre) {
  const auto world = makeWorld({{1000, 0}});
  const CameraIntrinsics k = CameraIntrinsics::fromFov(kSize, 60);
  const CameraPose a = handPose(300, -1.6, 1.2, 0, -3);
  const TruthDot t = computeTruthDot(*world, k, a, a);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.dot.x, 159.5, 1e-9);
  EXPECT_NEAR(t.dot.y, 119.5, 1e-9);
  EXPECT_EQ(t.hit.kind, RayHit::Ground);
  // Pitched 3° down from 1.2 m the centre ray meets the road 1.2 / tan 3° ahead.
  EXPECT_NEAR(t.hit.point.x() - 300, 1.2 / std::tan(3 * M_PI / 180), 1e-6);
}

TEST(SynthTruth, StraightDriveKeepsTheCentreColumnAndShowsParallax) {
  const auto world = makeWorld({{1000, 0}});
  const CameraIntrinsics k = CameraIntrinsics::fromFov(kSize, 60);
  const TruthDot t = computeTruthDot(*world, k, handPose(300, -1.6, 1.2, 0, -3), handPose(305, -1.6, 1.2, 0, -3));
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.dot.x - 159.5, 0.0, 1e-9);  // shift 0 on a straight road
  EXPECT_GT(t.dot.y, 119.5 + 3);            // the ground point came 5 m closer: it moved down
  EXPECT_NEAR(t.yawChangeDeg, 0, 1e-12);
}

TEST(SynthTruth, CentreOnTheSkyFollowsThePureRotation) {
  const auto world = makeWorld({{1000, 0}});
  const CameraIntrinsics k = CameraIntrinsics::fromFov(kSize, 60);
  // Looking 10° up: the centre ray meets nothing, so the dot is the point at
  // infinity; moving 5 m and yawing 2° left shifts it by the rotation only.
  const TruthDot t = computeTruthDot(*world, k, handPose(300, -1.6, 1.2, 0, 10), handPose(305, -1.6, 1.2, 2, 10));
  ASSERT_TRUE(t.valid);
  EXPECT_EQ(t.hit.kind, RayHit::Sky);
  const TruthDot still = computeTruthDot(*world, k, handPose(300, -1.6, 1.2, 0, 10), handPose(300, -1.6, 1.2, 2, 10));
  EXPECT_NEAR(t.dot.x, still.dot.x, 1e-9);
  EXPECT_NEAR(t.dot.y, still.dot.y, 1e-9);
  EXPECT_NEAR(t.yawChangeDeg, 2, 1e-9);
}

TEST(SynthTruth, LeftYawGivesAPositiveShift) {
  const auto world = makeWorld({{1000, 0}});
  const CameraIntrinsics k = CameraIntrinsics::fromFov(kSize, 60);
  const TruthDot t = computeTruthDot(*world, k, handPose(300, -1.6, 1.2, 0, -3), handPose(300, -1.6, 1.2, 2, -3));
  ASSERT_TRUE(t.valid);
  const double shift = t.dot.x - 159.5;
  EXPECT_GT(shift, 0);  // the earlier centre is now seen to the right
  EXPECT_NEAR(shift, k.fx * std::tan(2 * M_PI / 180), 0.05 * k.fx * std::tan(2 * M_PI / 180));
}

TEST(SynthTruth, DriveThroughALeftCurveHasPositiveShiftsAndStraightNearZero) {
  // 250 m straight, a 90° left bend of 80 m radius, then straight again.
  const auto world = makeWorld({{250, 0}, {80 * M_PI / 2, 1 / 80.0}, {400, 0}});
  SynthOptions o;
  o.style = SynthStyle::Mountain;
  o.size = kSize;
  o.frames = 1200;
  const CameraIntrinsics k = CameraIntrinsics::fromFov(kSize, o.fovDeg);
  const VehicleTrajectory traj(*world, o, k, 20);
  const auto& f = traj.frames();
  double straightSum = 0, straightMax = 0, curveMin = 1e9;
  int straightN = 0, curveN = 0;
  for (std::size_t t = 10; t < f.size(); t += 7) {
    const double sA = f[t - 10].s, sB = f[t].s;
    const TruthDot d = computeTruthDot(*world, k, f[t - 10].camera, f[t].camera);
    ASSERT_TRUE(d.valid);
    const double shift = d.dot.x - k.cx;
    if (sB < 200) {  // well before the bend
      straightSum += shift;
      straightMax = std::max(straightMax, std::abs(shift));
      ++straightN;
    } else if (sA > 250 + 30 && sB < 250 + 80 * M_PI / 2 - 10) {  // inside the bend
      curveMin = std::min(curveMin, shift);
      ++curveN;
    }
  }
  ASSERT_GT(straightN, 5);
  ASSERT_GT(curveN, 5);
  EXPECT_LT(std::abs(straightSum / straightN), 1.5);  // ≈ 0 (steering corrections only)
  EXPECT_LT(straightMax, 5.0);                        // within the Center class (±10 px at 640, ±5 at 320)
  EXPECT_GT(curveMin, 5.0);                           // a left bend: clearly positive
}

TEST(SynthTruth, ReprojectingWithTheTruthShiftAlignsTheCentreColumns) {
  const auto world = makeWorld({{1000, 0}});
  const CameraIntrinsics k = CameraIntrinsics::fromFov(kSize, 60);
  const CameraPose a = handPose(300, -1.6, 1.2, 0, -3), b = handPose(300, -1.6, 1.2, 3, -3);
  const TruthDot t = computeTruthDot(*world, k, a, b);
  ASSERT_TRUE(t.valid);
  FrameRenderer r(*world, k, false);
  cv::Mat fa, fb, la, lb;
  r.render(digihead::test::stillFrame(a, 300), {}, 1, fa, la);
  r.render(digihead::test::stillFrame(b, 300), {}, 2, fb, lb);
  cv::cvtColor(fa, fa, cv::COLOR_BGR2GRAY);
  cv::cvtColor(fb, fb, cv::COLOR_BGR2GRAY);
  const int cx = static_cast<int>(std::lround(k.cx)), dx = static_cast<int>(std::lround(t.dot.x));
  ASSERT_GT(dx - cx, 10);
  auto columnDiff = [&](int xb) {
    double sum = 0;
    int n = 0;
    for (int y = 60; y < 180; ++y)
      for (int o = -2; o <= 2; ++o) {
        sum += std::abs(int(fa.at<unsigned char>(y, cx + o)) - int(fb.at<unsigned char>(y, xb + o)));
        ++n;
      }
    return sum / n;
  };
  const double aligned = columnDiff(dx), unaligned = columnDiff(cx);
  EXPECT_LT(aligned, 0.5 * unaligned) << "aligned " << aligned << " unaligned " << unaligned;
  EXPECT_LT(aligned, 12.0);
}
