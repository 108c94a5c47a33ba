#include "synth/frame_renderer.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "synth_test_scene.h"

namespace digihead {
namespace {

// The renderer skips panel pixels that cannot be drawn (outside a tree's
// outline, behind nearer panels). Every figure of the project comes from its
// images, so skipping must never change a bit: rendered both ways, from views
// along the road, rolled, and turned sideways into the roadside, the images
// and labels are identical.
void expectSkippingChangesNothing(const SynthWorld& world, double sFrom, double sTo) {
  const CameraIntrinsics k = CameraIntrinsics::fromFov(cv::Size(320, 240), 60);
  FrameRenderer fast(world, k, false), exhaustive(world, k, false, true);
  int views = 0;
  long differing = 0;
  for (int i = 0; i < 8; ++i) {
    const double s = sFrom + (sTo - sFrom) * i / 7;
    const RoutePose rp = world.route().at(s);
    for (const double turn : {0.0, 35.0, -50.0}) {
      for (const double rollDeg : {0.0, 4.0}) {
        CameraPose cam = test::handPose(rp.x - 1.5 * std::sin(rp.heading), rp.y + 1.5 * std::cos(rp.heading), 1.2,
                                        rp.heading * 180 / M_PI + turn, -3);
        cam.rotation = cam.rotation * Eigen::AngleAxisd(rollDeg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const VehicleFrame f = test::stillFrame(cam, s);
        cv::Mat a, la, b, lb;
        fast.render(f, {}, 99, a, la);
        exhaustive.render(f, {}, 99, b, lb);
        differing += cv::countNonZero(a.reshape(1) != b.reshape(1)) + cv::countNonZero(la != lb);
        ++views;
      }
    }
  }
  EXPECT_EQ(views, 48);
  EXPECT_EQ(differing, 0);
}

TEST(FrameRenderer, SkippingUndrawablePanelPixelsChangesNoBitOnAMountainRoad) {
  // Bends both ways: trees, conifers, grass walls and rocks close to the road.
  const auto world = test::makeWorld({{150, 0}, {120, 1 / 60.0}, {150, 0}, {140, -1 / 45.0}, {200, 0}}, 17);
  expectSkippingChangesNothing(*world, 60, 700);
}

TEST(FrameRenderer, SkippingUndrawablePanelPixelsChangesNoBitInTheCity) {
  // Rows of facades hide one another: the coarse depth test's case.
  Route route = Route::city(4, 1200, CityGrid{}, SynthWorld::roadFor(SynthStyle::City));
  const double len = route.length();
  const SynthWorld world(SynthStyle::City, 4, std::move(route), 0, len);
  expectSkippingChangesNothing(world, 100, 900);
}

}  // namespace
}  // namespace digihead
