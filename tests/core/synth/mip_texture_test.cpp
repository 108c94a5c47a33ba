#include "synth/mip_texture.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace digihead {
namespace {

MipTexture flatTexture(double texel) { return MipTexture(256, 1, std::vector<float>(256 * 256, 0.5f), texel); }

TEST(MipTexture, LevelGrowsByOneForEachDoubling) {
  const MipTexture t = flatTexture(0.01);
  EXPECT_EQ(t.levelFor(0.01), 0);
  EXPECT_EQ(t.levelFor(0.014), 0);    // 1.4 texels
  EXPECT_EQ(t.levelFor(0.0142), 1);   // just over 1.4142: round(log2 1.42) = 1
  EXPECT_EQ(t.levelFor(0.04), 2);     // 4 texels
  EXPECT_EQ(t.levelFor(0.0565), 2);   // 5.65: below 4·√2 = 5.657
  EXPECT_EQ(t.levelFor(0.0566), 3);
  EXPECT_EQ(t.levels(), 9);          // 256 … 1 texels
  EXPECT_EQ(t.levelFor(1e30), 8);    // capped at the last level
}

TEST(MipTexture, LevelStepsAgreeWithTheFormulaEverywhere) {
  // The renderer reads levels off precomputed steps; they must give exactly the
  // formula's level, at and beside every step and across many decades.
  for (const double texel : {0.012, 0.015, 0.02, 0.05, 1.0, 2 * M_PI / 512}) {
    const MipTexture t(256, 1, std::vector<float>(256 * 256, 0.5f), texel);
    for (double m = 1e-6; m < 1e6; m *= 1.0137) ASSERT_EQ(t.levelFor(m), t.levelByFormula(m)) << texel << " " << m;
    for (int level = 1; level < t.levels(); ++level) {
      // Level k starts where t·√2 reaches 2^k, i.e. metres ≈ texel · 2^k / √2.
      const double start = texel * std::ldexp(1.0, level) / std::sqrt(2.0);
      for (double m = start * (1 - 1e-12); m < start * (1 + 1e-12); m = std::nextafter(m, 1e300))
        ASSERT_EQ(t.levelFor(m), t.levelByFormula(m)) << texel << " " << m;  // every double near the step
    }
    EXPECT_EQ(t.levelFor(0.0), 0);
    EXPECT_EQ(t.levelFor(-1.0), 0);
    EXPECT_EQ(t.levelFor(std::numeric_limits<double>::infinity()), t.levels() - 1);
  }
}

TEST(MipTexture, SampleIsBilinearAndWraps) {
  // A 2×2 texture 0 1 / 2 3: the centre of texel (0, 0) is (0.5, 0.5).
  const MipTexture t(2, 1, {0.f, 1.f, 2.f, 3.f}, 1.0);
  float v = -1;
  t.sample(0.5, 0.5, 0, &v);
  EXPECT_FLOAT_EQ(v, 0.f);
  t.sample(1.0, 0.5, 0, &v);
  EXPECT_FLOAT_EQ(v, 0.5f);  // halfway between texels 0 and 1
  t.sample(1.0, 1.0, 0, &v);
  EXPECT_FLOAT_EQ(v, 1.5f);  // the mean of all four
  t.sample(2.5, 0.5, 0, &v);
  EXPECT_FLOAT_EQ(v, 0.f);   // wrapped around to texel (0, 0)
  t.sample(-0.75, 0.5, 0, &v);
  EXPECT_FLOAT_EQ(v, 0.75f);  // negative coordinates floor down: between texels 0 and 1 of the tile to the left
  t.sample(-1.5, -0.5, 0, &v);
  EXPECT_FLOAT_EQ(v, 2.f);   // exactly on texel (0, 1) of the tile up and to the left
  t.sample(0.5, 0.5, 1, &v);
  EXPECT_FLOAT_EQ(v, 1.5f);  // level 1 is the box-filtered mean
}

}  // namespace
}  // namespace digihead
