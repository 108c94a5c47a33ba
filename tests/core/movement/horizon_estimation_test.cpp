#include "movement/horizon_estimation.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"
#include "test_support.h"

namespace digihead {
namespace {

// Flow of a camera moving straight ahead: every point runs away from the focus.
FlowVectors radialFlow(cv::Point2d focus, int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(0, 640), y(0, 480), k(0.03f, 0.2f);
  FlowVectors f;
  for (int i = 0; i < n; ++i) {
    const cv::Point2f p(x(rng), y(rng));
    const float s = k(rng);
    f.from.push_back(p);
    f.to.push_back(p + s * (p - cv::Point2f(focus)));
  }
  return f;
}

TEST(FocusOfExpansion, IsWhereTheFlowLinesMeet) {
  const auto e = focusOfExpansion(radialFlow({300.5, 200.25}, 200, 1));
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->point.x, 300.5, 1e-3);
  EXPECT_NEAR(e->point.y, 200.25, 1e-3);
  EXPECT_GE(e->inliers, 190);  // all but the few too short to count
}

TEST(FocusOfExpansion, MismatchedTracksDoNotMoveIt) {
  FlowVectors f = radialFlow({320, 210}, 200, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> x(0, 640), y(0, 480), angle(0, 6.2832f), length(2, 15);
  for (int i = 0; i < 40; ++i) {  // 1 track in 6 matched to the wrong corner: any direction
    const cv::Point2f p(x(rng), y(rng));
    const float a = angle(rng), l = length(rng);
    f.from.push_back(p);
    f.to.push_back(p + l * cv::Point2f(std::cos(a), std::sin(a)));
  }
  const auto e = focusOfExpansion(f);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->point.x, 320, 1.0);
  EXPECT_NEAR(e->point.y, 210, 1.0);
}

TEST(FocusOfExpansion, NoPointWithoutForwardMovement) {
  FlowVectors in = radialFlow({320, 210}, 200, 4);
  std::swap(in.from, in.to);  // reversing: the flow runs into the point
  EXPECT_FALSE(focusOfExpansion(in));
  FlowVectors pan;
  for (int i = 0; i < 100; ++i) {
    pan.from.emplace_back(static_cast<float>(6 * i), static_cast<float>(4 * i % 480));
    pan.to.push_back(pan.from.back() + cv::Point2f(5, 0));  // a pure pan: parallel lines
  }
  EXPECT_FALSE(focusOfExpansion(pan));
  FlowVectors still;
  for (int i = 0; i < 100; ++i) {
    still.from.emplace_back(static_cast<float>(6 * i), 100.f);
    still.to.push_back(still.from.back() + cv::Point2f(0.2f, 0.1f));  // standing: shorter than a pixel
  }
  EXPECT_FALSE(focusOfExpansion(still));
}

TEST(DriveCameraGeometry, DriveJsonOverridesTheEstimateAndIsChecked) {
  test::TempDir dir;
  test::writeImageDrive(dir.path(), 0, 3, {64, 48});
  Drive d = Drive::open(dir.path());
  d.setHorizonRow(20.5);
  d.save();
  const CameraGeometry g = driveCameraGeometry(Drive::open(dir.path()));
  EXPECT_EQ(g.source, HorizonSource::DriveJson);
  EXPECT_EQ(g.horizonRow, 20.5);
  EXPECT_EQ(g.centreColumn, 31.5);  // none given: the frame's middle column
  d.setHorizonRow(48);
  d.save();
  try {
    driveCameraGeometry(Drive::open(dir.path()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "drive.json").string());
    EXPECT_EQ(e.where(), "key 'horizon_row'");
  }
  test::writeText(dir / "drive.json",
                  R"({"format": "digihead-drive", "version": 1, "frames": "frames/%06d.png", "horizon_row": "high"})");
  try {
    Drive::open(dir.path());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "drive.json").string());
    EXPECT_EQ(e.where(), "key 'horizon_row'");
  }
}

TEST(DriveCameraGeometry, NumberedFramesGiveNoEstimateAndTheFrameCentre) {
  test::TempDir dir;
  test::writeImageDrive(dir.path(), 0, 12, {64, 48});
  const CameraGeometry g = driveCameraGeometry(Drive::open(dir.path()));
  EXPECT_EQ(g.source, HorizonSource::FrameCentre);
  EXPECT_EQ(g.horizonRow, 23.5);
}

}  // namespace
}  // namespace digihead
