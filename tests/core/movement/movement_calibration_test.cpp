#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/error.h"
#include "movement/movement_calibration.h"
#include "test_support.h"

using namespace digihead;

namespace {

MovementEstimate estimate(int frame, double shift, double rotation) {
  MovementEstimate e;
  e.frame = frame;
  e.shiftX = shift;
  e.shiftY = 0;
  e.rotationShiftX = rotation;
  return e;
}

// Dots whose shift is exactly 1.2·rotation + 0.7·parallax, over bends of both signs.
void exactDots(std::vector<GoldMovement>& gold, std::vector<MovementEstimate>& est) {
  for (int f = 0; f < 40; ++f) {
    const double r = 3.0 * (f - 20), p = 0.25 * r + 3 * ((f * 7) % 5 - 2);
    est.push_back(estimate(f, r + p, r));
    gold.push_back({f, 1.2 * r + 0.7 * p});
  }
}

}  // namespace

TEST(MovementCalibration, AppliesTheGainsToTheRotationAndTheParallaxPart) {
  const MovementCalibration c(1.2, 0.5);
  const MovementEstimate e = c.apply(estimate(7, 30, 25));
  EXPECT_DOUBLE_EQ(e.shiftX, 1.2 * 25 + 0.5 * 5);
  EXPECT_DOUBLE_EQ(e.rotationShiftX, 30);
  EXPECT_EQ(e.frame, 7);
  // Without a rotation part the whole shift counts as rotation.
  EXPECT_DOUBLE_EQ(c.apply(estimate(8, 10, std::numeric_limits<double>::quiet_NaN())).shiftX, 12);
  MovementEstimate none = estimate(9, std::numeric_limits<double>::quiet_NaN(), 1);
  none.flags = kNoEstimate;
  EXPECT_TRUE(std::isnan(c.apply(none).shiftX));
  EXPECT_DOUBLE_EQ(MovementCalibration().apply(estimate(1, 17, 11)).shiftX, 17);
}

TEST(MovementCalibration, RecoversTheGainsOfExactDots) {
  std::vector<GoldMovement> gold;
  std::vector<MovementEstimate> est;
  exactDots(gold, est);
  MovementCalibration::Options o;
  o.gainPriorSigma = 1e9;  // no prior: the exact gains
  const MovementCalibration c = MovementCalibration::fit(gold, est, o);
  EXPECT_NEAR(c.rotationGain(), 1.2, 1e-9);
  EXPECT_NEAR(c.parallaxGain(), 0.7, 1e-9);
  EXPECT_EQ(c.dots(), 40u);
}

// One round is ridge regression towards 1 with λ = (σ_dot/σ_gain)²: one dot
// with rotation 10 and shift 12 gives (400 + 120)/(400 + 100) = 1.04.
TEST(MovementCalibration, ThePriorHoldsFewDotsNearTheDetectorsOwnAnswer) {
  MovementCalibration::Options o;
  o.rounds = 1;
  const MovementCalibration one = MovementCalibration::fit({{5, 12}}, {estimate(5, 10, 10)}, o);
  EXPECT_NEAR(one.rotationGain(), 520.0 / 500.0, 1e-12);
  EXPECT_NEAR(one.parallaxGain(), 1.0, 1e-12);
  // Dots on straight road (both parts 0) say nothing: the gains stay 1.
  const MovementCalibration straight =
      MovementCalibration::fit({{1, 0.5}, {2, -0.4}}, {estimate(1, 0, 0), estimate(2, 0, 0)});
  EXPECT_DOUBLE_EQ(straight.rotationGain(), 1.0);
  EXPECT_DOUBLE_EQ(straight.parallaxGain(), 1.0);
  // No dots at all, or dots without a valid estimate: 1 and 1 as well.
  MovementEstimate invalid = estimate(3, 20, 20);
  invalid.flags = kNoEstimate;
  const MovementCalibration none = MovementCalibration::fit({{3, 40}}, {invalid});
  EXPECT_DOUBLE_EQ(none.rotationGain(), 1.0);
  EXPECT_EQ(none.dots(), 0u);
}

// A detection that is simply wrong (a near wall tracked) must not pull the
// gains: the robust rounds discount it, plain least squares does not.
TEST(MovementCalibration, AWrongDetectionDoesNotPullTheGains) {
  std::vector<GoldMovement> gold;
  std::vector<MovementEstimate> est;
  exactDots(gold, est);
  est.push_back(estimate(100, -70, -70));
  gold.push_back({100, 32});
  MovementCalibration::Options o;
  o.gainPriorSigma = 1e9;
  const MovementCalibration robust = MovementCalibration::fit(gold, est, o);
  EXPECT_NEAR(robust.rotationGain(), 1.2, 0.01);
  EXPECT_NEAR(robust.parallaxGain(), 0.7, 0.05);
  o.rounds = 1;
  const MovementCalibration plain = MovementCalibration::fit(gold, est, o);
  EXPECT_GT(std::abs(plain.rotationGain() - 1.2), 0.05);
}

TEST(MovementCalibration, SavesAndLoadsAndNamesWhatIsWrongInAFile) {
  test::TempDir tmp;
  MovementCalibration c(1.15, 0.72);
  c.setProvenance({{"detector", "klt"}});
  c.save(tmp / "c.json");
  const MovementCalibration back = MovementCalibration::load(tmp / "c.json");
  EXPECT_DOUBLE_EQ(back.rotationGain(), 1.15);
  EXPECT_DOUBLE_EQ(back.parallaxGain(), 0.72);
  EXPECT_EQ(back.provenance()["detector"], "klt");

  auto expectError = [&](const std::string& text, const std::string& where) {
    test::writeText(tmp / "bad.json", text);
    try {
      (void)MovementCalibration::load(tmp / "bad.json");
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(e.file().find("bad.json"), std::string::npos);
      EXPECT_NE(e.where().find(where), std::string::npos) << e.what();
    }
  };
  expectError(R"({"format": "digihead-movement-calibration", "version": 1, "rotation_gain": 1})", "parallax_gain");
  expectError(R"({"format": "digihead-accel-model", "version": 1})", "format");
  expectError(R"({"format": "digihead-movement-calibration", "version": 2, "rotation_gain": 1, "parallax_gain": 1})",
              "version");
  expectError(R"({"format": "digihead-movement-calibration", "version": 1, "rotation_gain": 1e999})", "");
  expectError(R"({"format": "digihead-movement-calibration", "vers)", "line 1");
  EXPECT_THROW((void)MovementCalibration::load(tmp / "missing.json"), InputError);
}
