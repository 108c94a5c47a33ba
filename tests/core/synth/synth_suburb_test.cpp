// The suburb style: the street grid made hard for region classifiers. Each
// test pins one thing the style renders, and that the truth masks stay exact.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "drive/annotation_store.h"
#include "synth/frame_renderer.h"
#include "synth/synthetic_drive.h"
#include "synth/vehicle_trajectory.h"
#include "synth_test_scene.h"
#include "test_support.h"

namespace digihead {
namespace {

using digihead::test::TempDir;

SynthWorld suburbWorld(std::uint64_t seed, SynthConditions c = SynthConditions::Day) {
  Route route = Route::city(seed, 2500, SynthWorld::gridFor(SynthStyle::Suburb), SynthWorld::roadFor(SynthStyle::Suburb));
  const double len = route.length();
  return SynthWorld(SynthStyle::Suburb, seed, std::move(route), 0, len, c);
}

bool inside(const GroundShadow& g, const Eigen::Vector2d& q) {
  const auto& o = g.outline;
  for (std::size_t k = 0; k < o.size(); ++k) {
    const Eigen::Vector2d e = o[(k + 1) % o.size()] - o[k], r = q - o[k];
    if (e.x() * r.y() - e.y() * r.x() < 0) return false;  // counter-clockwise hull
  }
  return o.size() >= 3;
}

bool inAnyShadow(const SynthWorld& w, const Eigen::Vector2d& q, double margin) {
  for (const GroundShadow& g : w.shadows()) {
    if ((g.centre - q).norm() > g.radius + margin) continue;
    if (inside(g, q)) return true;
    for (const double dx : {-margin, margin})
      for (const double dy : {-margin, margin})
        if (inside(g, q + Eigen::Vector2d(dx, dy))) return true;
  }
  return false;
}

Eigen::Vector2d groundPoint(const Route& r, double s, double d) {
  const RoutePose p = r.at(s);
  return Eigen::Vector2d(p.x, p.y) + d * Eigen::Vector2d(-std::sin(p.heading), std::cos(p.heading));
}

// A camera 1.2 m up, `back` metres before route position s on the own lane, looking along the road.
CameraPose behind(const SynthWorld& w, double s, double back) {
  const double d = w.road().ownLaneCentre(false);
  const Eigen::Vector2d c = groundPoint(w.route(), s - back, d);
  return test::handPose(c.x(), c.y(), 1.2, w.route().at(s - back).heading * 180 / M_PI, -3);
}

cv::Point2d project(const CameraIntrinsics& k, const CameraPose& cam, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = cam.rotation.transpose() * (p - cam.position);
  return {k.cx + k.fx * q.x() / q.z(), k.cy + k.fy * q.y() / q.z()};
}

double brightness(const cv::Mat& bgr, cv::Point2d at) {
  const cv::Rect box(static_cast<int>(at.x) - 2, static_cast<int>(at.y) - 2, 5, 5);
  const cv::Scalar m = cv::mean(bgr(box));
  return m[0] + m[1] + m[2];
}

bool straight(const Route& r, double s0, double s1) {
  return std::abs(std::remainder(r.at(s1).heading - r.at(s0).heading, 2 * M_PI)) < 1e-6 &&
         std::abs(r.at(0.5 * (s0 + s1)).curvature) < 1e-9;
}

TEST(SuburbStyle, IsAStyleOfItsOwnWithConditions) {
  EXPECT_EQ(synthStyleFromString("suburb"), SynthStyle::Suburb);
  EXPECT_EQ(toString(SynthStyle::Suburb), "suburb");
  EXPECT_EQ(synthConditionsFromString("dusk"), SynthConditions::Dusk);
  EXPECT_EQ(toString(SynthConditions::Wet), "wet");
  EXPECT_THROW(synthConditionsFromString("night"), std::invalid_argument);
  SynthOptions o;
  o.style = SynthStyle::City;
  o.conditions = SynthConditions::Wet;
  EXPECT_THROW(o.validate(), std::invalid_argument);  // conditions are the suburb's
  o.style = SynthStyle::Suburb;
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.toJson()["conditions"], "wet");
  EXPECT_EQ(o.effectiveName(), "suburb-wet-r1-s1");
  o.style = SynthStyle::City;
  o.conditions = SynthConditions::Day;
  EXPECT_FALSE(o.toJson().contains("conditions"));  // the other styles' drive.json as before
}

TEST(SuburbStyle, SameOptionsGiveByteIdenticalFilesAndAnotherSeedOthers) {
  SynthOptions o;
  o.style = SynthStyle::Suburb;
  o.conditions = SynthConditions::Dusk;
  o.frames = 12;
  o.size = cv::Size(96, 72);
  o.seed = 6;
  o.routeSeed = 13;
  TempDir a, b, c;
  generateSyntheticDrive(o, a.path(), {}, SynthRun{1, true});
  generateSyntheticDrive(o, b.path(), {}, SynthRun{2, true});
  const auto fa = test::filesUnder(a.path()), fb = test::filesUnder(b.path());
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name;
  }
  o.seed = 7;
  generateSyntheticDrive(o, c.path(), {}, SynthRun{2, true});
  EXPECT_NE(test::readText(c / "frames/000005.jpg"), fa.at("frames/000005.jpg"));
}

TEST(SuburbStyle, CastShadowsDarkenTheRoadButKeepItSafe) {
  const SynthWorld w = suburbWorld(21);
  ASSERT_GT(w.shadows().size(), 100u);
  const CameraIntrinsics k = CameraIntrinsics::fromFov(cv::Size(320, 240), 60);
  FrameRenderer r(w, k, false);
  const double d = w.road().ownLaneCentre(false);
  // Pairs of own-lane points 8 m and 12 m ahead of a camera on a straight: one in a shadow, one in the sun.
  int pairs = 0;
  for (double s = 700; s < w.route().length() - 300 && pairs < 6; s += 1.0) {
    if (!straight(w.route(), s - 12, s + 4)) continue;
    const Eigen::Vector2d shaded = groundPoint(w.route(), s, d), lit = groundPoint(w.route(), s + 3, d);
    if (!inAnyShadow(w, shaded, 0.0)) continue;
    if (inAnyShadow(w, lit, 1.0)) continue;
    // the shaded point must be deep in its shadow (not in a tree's dappled one or a penumbra)
    bool deep = true;
    for (const double dd : {-0.4, 0.4})
      for (const double ds : {-0.4, 0.4}) deep = deep && inAnyShadow(w, groundPoint(w.route(), s + ds, d + dd), 0.0);
    if (!deep) continue;
    const CameraPose cam = behind(w, s, 10);
    cv::Mat bgr, labels;
    r.render(test::stillFrame(cam, s - 10), {}, 5, bgr, labels);
    const cv::Point2d ps = project(k, cam, Eigen::Vector3d(shaded.x(), shaded.y(), 0));
    const cv::Point2d pl = project(k, cam, Eigen::Vector3d(lit.x(), lit.y(), 0));
    if (labels.at<unsigned char>(cv::Point(ps)) != kSafe || labels.at<unsigned char>(cv::Point(pl)) != kSafe) {
      ADD_FAILURE() << "own lane not safe at s " << s;
      continue;
    }
    EXPECT_LT(brightness(bgr, ps), 0.85 * brightness(bgr, pl)) << "s " << s;
    s += 40;
    ++pairs;
  }
  EXPECT_GE(pairs, 3);
}

TEST(SuburbStyle, ParkedCarsAndPedestriansAreUnsafeInTruthAndTheEmptyKerbStripSafe) {
  const SynthWorld w = suburbWorld(22);
  const CameraIntrinsics k = CameraIntrinsics::fromFov(cv::Size(320, 240), 60);
  FrameRenderer r(w, k, false);
  const RoadProfile& road = w.road();
  const double kerbStrip = -(road.travelHalfWidth() + 0.5 * road.parkingWidth);  // right of the own lane
  int cars = 0, people = 0, emptyStrip = 0;
  for (double s = 700; s < w.route().length() - 300 && (cars < 4 || people < 4 || emptyStrip < 4); s += 2.0) {
    if (!straight(w.route(), s - 14, s + 2)) continue;
    const CameraPose cam = behind(w, s, 12);
    cv::Mat bgr, labels;
    bool rendered = false;
    auto labelAt = [&](const Eigen::Vector3d& p) {
      if (!rendered) { r.render(test::stillFrame(cam, s - 12), {}, 5, bgr, labels); rendered = true; }
      const cv::Point px(project(k, cam, p));
      return cv::Rect(0, 0, k.size.width, k.size.height).contains(px) ? int(labels.at<unsigned char>(px)) : -1;
    };
    std::vector<std::uint32_t> near;
    const Eigen::Vector2d at = groundPoint(w.route(), s, kerbStrip);
    w.panelsNear(at.x(), at.y(), 1.6, near);
    bool occupied = false;
    for (const std::uint32_t i : near) {
      const Panel& p = w.panels()[i];
      const Eigen::Vector3d centre = p.origin + 0.5 * p.u + 0.6 * p.v;
      if ((Eigen::Vector2d(centre.x(), centre.y()) - at).norm() > 1.6) continue;
      if (p.material == PanelMaterial::CarBody || p.material == PanelMaterial::Person) occupied = true;
      // The face towards the camera, seen from 12 m behind: nothing stands between in the kerb strip.
      const Eigen::Vector3d n = p.u.cross(p.v);
      if (std::abs(n.normalized().dot(cam.rotation.col(2))) < 0.7) continue;
      if ((centre - cam.position).dot(cam.rotation.col(2)) > 14) continue;
      if (p.material == PanelMaterial::CarBody || p.material == PanelMaterial::CarFront) {
        EXPECT_EQ(labelAt(p.origin + 0.5 * p.u + 0.5 * p.v), kUnsafe) << "car at s " << s;
        ++cars;
      } else if (p.material == PanelMaterial::Person) {
        EXPECT_EQ(labelAt(p.origin + 0.5 * p.u + 0.6 * p.v), kUnsafe) << "pedestrian at s " << s;
        ++people;
      }
    }
    if (!occupied && emptyStrip < 4) {
      std::vector<std::uint32_t> wider;
      w.panelsNear(at.x(), at.y(), 6, wider);
      bool clear = true;
      for (const std::uint32_t i : wider) {
        const Panel& p = w.panels()[i];
        const Eigen::Vector3d c = p.origin + 0.5 * p.u;
        if ((Eigen::Vector2d(c.x(), c.y()) - at).norm() < 6) clear = false;
      }
      if (clear) {
        EXPECT_EQ(labelAt(Eigen::Vector3d(at.x(), at.y(), 0)), kSafe) << "empty kerb strip at s " << s;
        ++emptyStrip;
      }
    }
  }
  EXPECT_GE(cars, 4);
  EXPECT_GE(people, 4);
  EXPECT_GE(emptyStrip, 4);
}

TEST(SuburbStyle, ExposureAndWhiteBalanceDriftOnlyInTheSuburb) {
  auto spread = [](SynthStyle style, double& gainSpread, double& balanceSpread) {
    SynthOptions o;
    o.style = style;
    o.frames = 150;
    o.seed = 3;
    Route route = Route::city(9, 2500, SynthWorld::gridFor(style), SynthWorld::roadFor(style));
    const double len = route.length();
    const SynthWorld w(style, 9, std::move(route), 0, len);
    const VehicleTrajectory t(w, o, CameraIntrinsics::fromFov(o.size, o.fovDeg), 700);
    double gLo = 1e9, gHi = -1e9, bLo = 1e9, bHi = -1e9;
    for (const VehicleFrame& f : t.frames()) {
      gLo = std::min(gLo, f.exposureGain);
      gHi = std::max(gHi, f.exposureGain);
      for (const double b : f.whiteBalance) { bLo = std::min(bLo, b); bHi = std::max(bHi, b); }
    }
    gainSpread = gHi / gLo;
    balanceSpread = bHi - bLo;
  };
  double g = 0, b = 0;
  spread(SynthStyle::Suburb, g, b);
  EXPECT_GT(g, 1.15);  // the gain hunts by more than 15 % within five seconds
  EXPECT_GT(b, 0.04);  // and a channel's balance by more than 4 %
  spread(SynthStyle::City, g, b);
  EXPECT_EQ(b, 0.0);   // the city's camera stays neutral
}

TEST(SuburbStyle, DuskIsDarkerAndWarmerAndWetRoadIsDarker) {
  const CameraIntrinsics k = CameraIntrinsics::fromFov(cv::Size(160, 120), 60);
  cv::Scalar mean[3];
  int i = 0;
  for (const SynthConditions c : {SynthConditions::Day, SynthConditions::Dusk, SynthConditions::Wet}) {
    const SynthWorld w = suburbWorld(23, c);
    FrameRenderer r(w, k, false);
    cv::Mat bgr, labels;
    r.render(test::stillFrame(behind(w, 900, 10), 890), {}, 5, bgr, labels);
    mean[i++] = cv::mean(bgr(cv::Rect(0, 80, 160, 40)));  // the road in front
  }
  EXPECT_LT(mean[1][0], mean[0][0]);                            // dusk: less blue
  EXPECT_GT(mean[1][2] / mean[1][0], mean[0][2] / mean[0][0]);  // redder than blue, more than by day
  EXPECT_LT(mean[2][1], mean[0][1]);                            // wet asphalt is darker
}

}  // namespace
}  // namespace digihead

namespace digihead {
namespace {

TEST(CliSynthSuburb, WritesASuburbDriveWithItsConditionsAndRefusesThemForOtherStyles) {
  test::TempDir d;
  const std::string cli = std::string(DIGIHEAD_CLI) + " synth --frames 4 --size 64x48 --seed 2 --quiet ";
  const auto ok = test::runCommand(cli + "--style suburb --conditions wet --out " + (d / "drive").string());
  ASSERT_EQ(ok.exitCode, 0) << ok.err;
  const auto j = nlohmann::json::parse(test::readText(d / "drive/drive.json"));
  EXPECT_EQ(j["generator"]["options"]["style"], "suburb");
  EXPECT_EQ(j["generator"]["options"]["conditions"], "wet");
  EXPECT_EQ(j["name"], "suburb-wet-r2-s2");
  const auto bad = test::runCommand(cli + "--style city --conditions wet --out " + (d / "city").string());
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.err.find("--conditions dusk|wet needs --style suburb"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace digihead
