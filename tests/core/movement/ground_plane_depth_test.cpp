#include "movement/ground_plane_depth.h"

#include <cmath>

#include <gtest/gtest.h>

namespace digihead {
namespace {

// The road seen by a camera pitched 3° down: the horizon at y_h = −tan 3°,
// inverse depth growing linearly below it, 0.24 baselines at the centre
// (the road 23 m ahead after a 5.5 m move: the mountain drives' case).
constexpr double kHorizon = -0.052407779283041196;  // −tan(3°)
constexpr double kCentreRho = 0.24;
double roadRho(double y) { return kCentreRho * (y - kHorizon) / -kHorizon; }

TEST(GroundPlaneDepth, ReadsTheRoadAtTheCentreFromTracksAboveIt) {
  // Only road tracks between the horizon and the centre row survive (the
  // nearer road below the centre fails the forward–backward check): their
  // mean is half the centre's ρ, the plane through them is exact.
  std::vector<DepthSample> s;
  double mean = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) {
      const double x = -0.2 + 0.1 * i, y = kHorizon + 0.01 * (j + 0.5);
      s.push_back({x, y, roadRho(y)});
      mean += roadRho(y) / 20;
    }
  const auto rho = groundPlaneInverseDepth(s);
  ASSERT_TRUE(rho.has_value());
  EXPECT_NEAR(*rho, kCentreRho, 1e-12);
  EXPECT_NEAR(mean, 0.5 * kCentreRho, 0.05);  // what the neighbourhood mean would have said
}

TEST(GroundPlaneDepth, OffPlaneTracksStopCounting) {
  std::vector<DepthSample> s;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j) {
      const double x = -0.25 + 0.1 * i, y = kHorizon + 0.015 * j + 0.005;
      s.push_back({x, y, roadRho(y)});
    }
  // Trees at the bend (near, but standing up: constant ρ up the trunk) and far hills.
  for (int j = 0; j < 6; ++j) s.push_back({0.15, -0.09 + 0.01 * j, 0.40});
  for (int i = 0; i < 6; ++i) s.push_back({-0.2 + 0.08 * i, -0.08, 0.004});
  const auto rho = groundPlaneInverseDepth(s);
  ASSERT_TRUE(rho.has_value());
  EXPECT_NEAR(*rho, kCentreRho, 0.01);
  // Without the reweighting (one weighted least-squares pass) the outliers pull it far off.
  GroundPlaneDepthOptions once;
  once.iterations = 1;
  once.minSupport = 0;
  const auto plain = groundPlaneInverseDepth(s, once);
  ASSERT_TRUE(plain.has_value());
  EXPECT_GT(std::abs(*plain - kCentreRho), 0.05);
}

TEST(GroundPlaneDepth, TracksHighAboveTheCentreAreNotGround) {
  std::vector<DepthSample> s;
  for (int i = 0; i < 12; ++i) s.push_back({-0.3 + 0.05 * i, -0.2 - 0.01 * (i % 3), roadRho(-0.2)});
  EXPECT_FALSE(groundPlaneInverseDepth(s).has_value());  // all above maxAbove (≈ 6°)
}

TEST(GroundPlaneDepth, NoAnswerWithoutSupportOrForAPlaneSeenFromBelow) {
  std::vector<DepthSample> few;
  for (int i = 0; i < 7; ++i) few.push_back({0.05 * (i % 3) - 0.05, 0.02 * i, roadRho(0.02 * i)});
  EXPECT_FALSE(groundPlaneInverseDepth(few).has_value());  // 7 < minSupport 8
  few.push_back({0.1, 0.01, roadRho(0.01)});
  EXPECT_TRUE(groundPlaneInverseDepth(few).has_value());

  // ρ falling downwards (an overhang, or a bad pose): not the ground.
  std::vector<DepthSample> ceiling;
  for (int i = 0; i < 10; ++i) ceiling.push_back({0.03 * i, 0.02 * i, 0.3 - 0.5 * 0.02 * i});
  EXPECT_FALSE(groundPlaneInverseDepth(ceiling).has_value());
  // A plane whose horizon is below the centre (ρ ≤ 0 there): the centre sees beyond it.
  std::vector<DepthSample> beyond;
  for (int i = 0; i < 10; ++i) beyond.push_back({0.03 * i, 0.05 + 0.02 * i, 2.0 * (0.05 + 0.02 * i) - 0.2});
  EXPECT_FALSE(groundPlaneInverseDepth(beyond).has_value());
}

}  // namespace
}  // namespace digihead
