#include <gtest/gtest.h>

#include <cmath>

#include "drive/annotation_store.h"
#include "synth/frame_renderer.h"
#include "synth_test_scene.h"

using namespace digihead;
using digihead::test::handPose;
using digihead::test::makeWorld;

namespace {

struct Rendered {
  cv::Mat bgr, labels;
  CameraIntrinsics k;
  CameraPose pose;
};

Rendered renderStraight() {
  static const auto world = makeWorld({{1000, 0}});
  Rendered r;
  r.k = CameraIntrinsics::fromFov(cv::Size(320, 240), 60);
  const RoadProfile road = world->road();
  r.pose = handPose(300, road.ownLaneCentre(false), 1.2, 0, -3);
  FrameRenderer fr(*world, r.k, false);
  fr.render(digihead::test::stillFrame(r.pose, 300), {}, 7, r.bgr, r.labels);
  return r;
}

}  // namespace

TEST(SynthRegions, MasksHoldOnlyZeroOneTwo) {
  const Rendered r = renderStraight();
  ASSERT_EQ(r.labels.type(), CV_8UC1);
  EXPECT_NO_THROW(validateRegionMask(r.labels, "truth"));
  int counts[3] = {0, 0, 0};
  for (int y = 0; y < r.labels.rows; ++y)
    for (int x = 0; x < r.labels.cols; ++x) ++counts[r.labels.at<unsigned char>(y, x)];
  EXPECT_GT(counts[kSafe], 1000);
  EXPECT_GT(counts[kUnannotated], 500);  // the oncoming lane
  EXPECT_GT(counts[kUnsafe], 10000);
  // Everything above the horizon is unsafe.
  for (int x = 0; x < r.labels.cols; ++x) EXPECT_EQ(r.labels.at<unsigned char>(0, x), kUnsafe);
}

TEST(SynthRegions, OwnLaneInTheMaskIsWhereTheGeometryPutsIt) {
  const Rendered r = renderStraight();
  const RoadProfile road = SynthWorld::roadFor(SynthStyle::Mountain);
  double lo, hi;
  road.ownLane(false, lo, hi);
  // The lane's edges 12 m ahead (route heads east, so d is world y).
  cv::Point2d pl, ph;
  ASSERT_TRUE(r.pose.project(r.k, Eigen::Vector3d(312, lo, 0), pl));
  ASSERT_TRUE(r.pose.project(r.k, Eigen::Vector3d(312, hi, 0), ph));
  ASSERT_NEAR(pl.y, ph.y, 1e-9);
  const int y = static_cast<int>(std::lround(pl.y));
  const int left = static_cast<int>(std::lround(ph.x)), right = static_cast<int>(std::lround(pl.x));  // hi = left edge
  ASSERT_GT(right - left, 20);
  for (int x = left + 2; x <= right - 2; ++x) EXPECT_EQ(r.labels.at<unsigned char>(y, x), kSafe) << x;
  EXPECT_EQ(r.labels.at<unsigned char>(y, left - 3), kUnannotated);  // the oncoming lane
  EXPECT_EQ(r.labels.at<unsigned char>(y, right + 3), kUnannotated);  // asphalt beyond the edge line
  EXPECT_EQ(r.labels.at<unsigned char>(y, right + 14), kUnsafe);      // gravel shoulder
}

TEST(SynthRegions, RenderedRoadPixelsAgreeWithTheMask) {
  const Rendered r = renderStraight();
  // Asphalt (lanes 0 and 1) is grey and dark; the lower half's unsafe ground
  // (gravel, grass) is coloured and brighter.
  double sat[3] = {0, 0, 0}, lum[3] = {0, 0, 0};
  int n[3] = {0, 0, 0};
  for (int y = r.bgr.rows / 2 + 20; y < r.bgr.rows; ++y)
    for (int x = 0; x < r.bgr.cols; ++x) {
      const cv::Vec3b p = r.bgr.at<cv::Vec3b>(y, x);
      const int l = r.labels.at<unsigned char>(y, x);
      const int mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
      sat[l] += mx - mn;
      lum[l] += (p[0] + p[1] + p[2]) / 3.0;
      ++n[l];
    }
  for (int l = 0; l < 3; ++l) {
    ASSERT_GT(n[l], 100) << l;
    sat[l] /= n[l];
    lum[l] /= n[l];
  }
  EXPECT_LT(sat[kSafe], 12);
  EXPECT_LT(sat[kUnannotated], 14);
  EXPECT_GT(sat[kUnsafe], sat[kSafe] + 8);
  EXPECT_GT(lum[kUnsafe], lum[kSafe]);
}
