#include "accel/accel_features.h"
#include "accel/accel_feature_stream.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace digihead {
namespace {

// Independent of the TIDS: a plain loop over the samples.
double naiveWindow(const std::vector<double>& x, int t, AccelWindow w) {
  double s = 0;
  for (int i = t - w.back + 1; i <= t - w.back + w.length; ++i) s += x[static_cast<std::size_t>(i)];
  return s;
}

double naiveFeature(const AccelFeatureDef& d, const std::vector<double>& x, int t) {
  const double a = naiveWindow(x, t, d.a);
  switch (d.kind) {
    case AccelFeatureDef::Kind::Sum: return a;
    case AccelFeatureDef::Kind::Squared: return a * a;
    case AccelFeatureDef::Kind::Cubed: return a * a * a;
    case AccelFeatureDef::Kind::Divided: return a / d.divA;
    case AccelFeatureDef::Kind::DifferenceOfMeans: return a / d.divA - naiveWindow(x, t, d.b) / d.divB;
  }
  return NAN;
}

std::vector<double> ramp(int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = i;
  return x;
}

TEST(AccelFeatures, ThereAre74AsInFigure19) {
  const AccelFeatures f;
  EXPECT_EQ(f.count(), 74u);
  EXPECT_EQ(AccelFeatures::thesisFeatureNames().size(), 74u);
  EXPECT_EQ(f.maxBack(), 50);
  EXPECT_EQ(f.names().front(), "back 45, length 45");
  EXPECT_EQ(f.names()[36], "(back 20, length 10)/10 - (back 15, length 5)/5");
  EXPECT_EQ(f.names()[37], "back 20, length 5");
  EXPECT_EQ(f.names().back(), "(back 30, length 20)/20 - (back 20, length 20)/20");
  const AccelFeatures wide(AccelFeatures::Options{true});
  EXPECT_EQ(wide.count(), 80u);
  EXPECT_EQ(wide.maxBack(), 200);
}

TEST(AccelFeatures, ParsesEveryFormOfFigure19) {
  const auto sq = AccelFeatureDef::parse("(back 10, length 5) squared");
  EXPECT_EQ(sq.kind, AccelFeatureDef::Kind::Squared);
  EXPECT_EQ(sq.a, (AccelWindow{10, 5}));
  const auto div = AccelFeatureDef::parse("(back 45, length 45) /5");
  EXPECT_EQ(div.kind, AccelFeatureDef::Kind::Divided);
  EXPECT_EQ(div.divA, 5);
  const auto diff = AccelFeatureDef::parse("(back 35, length 15)/15 - (back 25, length 5)/5");
  EXPECT_EQ(diff.kind, AccelFeatureDef::Kind::DifferenceOfMeans);
  EXPECT_EQ(diff.a, (AccelWindow{35, 15}));
  EXPECT_EQ(diff.b, (AccelWindow{25, 5}));
  EXPECT_EQ(diff.divA, 15);
  EXPECT_EQ(diff.divB, 5);
  EXPECT_EQ(AccelFeatureDef::parse("(back 5, length 5) cubed").kind, AccelFeatureDef::Kind::Cubed);
  EXPECT_THROW(AccelFeatureDef::parse("back 5, length 6"), std::invalid_argument);
  EXPECT_THROW(AccelFeatureDef::parse("(back 5, length 5) halved"), std::invalid_argument);
  EXPECT_THROW(AccelFeatureDef::parse("back 5, length 5 extra"), std::invalid_argument);
  EXPECT_THROW(AccelFeatureDef::parse("(back 5, length 5)/0"), std::invalid_argument);
}

// Reading note 5's worked values: x_i = i, t = 99.
TEST(AccelFeatures, WorkedValuesOnARamp) {
  const std::vector<double> x = ramp(100);
  Tids t(8);
  t.append(x);
  const AccelFeatures f;
  std::vector<double> out(f.count());
  f.compute(t, 99, out);
  const auto value = [&](const std::string& name) {
    const auto names = f.names();
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return out[static_cast<std::size_t>(it - names.begin())];
  };
  EXPECT_EQ(value("back 30, length 15"), 1155);  // 70 + … + 84
  EXPECT_EQ(value("(back 5, length 5) squared"), 485.0 * 485.0);
  EXPECT_EQ(value("(back 10, length 5) squared"), 211600);  // (90 + … + 94)² = 460²
  EXPECT_EQ(value("(back 10, length 5) cubed"), 460.0 * 460.0 * 460.0);
  EXPECT_EQ(value("back 30, length 30"), 2535);  // 70 + … + 99
  EXPECT_EQ(value("(back 45, length 45) /5"), (55 + 99) * 45 / 2 / 5.0);
  // On a ramp every mean of a later window is larger by the shift of its centre.
  EXPECT_DOUBLE_EQ(value("(back 20, length 20)/20 - (back 10, length 10)/10"), 89.5 - 94.5);
}

TEST(AccelFeatures, EveryFeatureMatchesANaiveComputationOnRandomData) {
  std::mt19937 rng(11);
  std::normal_distribution<double> v(0.5, 2.0);
  std::vector<double> x(700);
  for (double& e : x) e = v(rng);
  for (int blockSize : {7, 64, 1024}) {
    Tids t(blockSize);
    t.append(x);
    const AccelFeatures f(AccelFeatures::Options{true});
    std::vector<double> out(f.count());
    for (int s = f.maxBack() - 1; s < 700; s += 13) {
      f.compute(t, s, out);
      for (std::size_t k = 0; k < f.count(); ++k) {
        const double naive = naiveFeature(f.definitions()[k], x, s);
        ASSERT_NEAR(out[k], naive, 1e-9 * std::max(1.0, std::abs(naive)))
            << f.definitions()[k].name << " at t=" << s << " n=" << blockSize;
      }
    }
  }
}

TEST(AccelFeatureStream, SmoothingIsTheMeanOfItselfAndThePreviousW) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 100};
  const std::vector<double> s = smoothTrailing(x, 2, 4);
  ASSERT_EQ(s.size(), 7u);
  EXPECT_TRUE(std::isnan(s[0]));
  EXPECT_TRUE(std::isnan(s[1]));
  EXPECT_EQ(s[2], 2);
  EXPECT_EQ(s[5], 5);
  EXPECT_EQ(s[6], 37);
  const std::vector<double> same = smoothTrailing(x, 0);
  EXPECT_EQ(same, x);
}

TEST(AccelFeatureStream, EarlyFramesHaveNoRowAndRowsUseTheRightSamples) {
  PerFrameAccel p;
  p.firstFrame = 100;
  p.lateral.assign(3, NAN);  // frames 100–102 precede the first sample
  for (int i = 0; i < 200; ++i) p.lateral.push_back(i);
  p.samplesOnFrame.assign(p.lateral.size(), 1);

  const AccelFeatureStream plain(p, {});
  EXPECT_EQ(plain.firstReadyFrame(), 103 + 49);
  EXPECT_FALSE(plain.ready(151));
  EXPECT_TRUE(plain.ready(152));
  EXPECT_TRUE(plain.ready(302));
  EXPECT_FALSE(plain.ready(303));
  EXPECT_THROW((void)plain.row(151), std::out_of_range);
  // Frame 202 holds sample 99: the worked example again.
  EXPECT_EQ(plain.row(202)[0], (55 + 99) * 45 / 2.0);  // back 45, length 45

  AccelFeatureOptions o;
  o.smoothWindow = 10;
  const AccelFeatureStream smooth(p, o);
  EXPECT_EQ(smooth.firstReadyFrame(), 103 + 10 + 49);
  // Smoothing a ramp with the 10 previous samples shifts it back by 5.
  EXPECT_DOUBLE_EQ(smooth.row(202)[0], (50 + 94) * 45 / 2.0);
}

}  // namespace
}  // namespace digihead
