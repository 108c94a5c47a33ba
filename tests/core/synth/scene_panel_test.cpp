#include "synth/scene_panel.h"

#include <gtest/gtest.h>

#include "synth/synth_random.h"
#include "synth/texture_bank.h"

namespace digihead {
namespace {

Panel tree(PanelMaterial material, double width, double height, float trunk, std::uint32_t seed) {
  Panel p;
  p.material = material;
  p.origin = Eigen::Vector3d::Zero();
  p.u = Eigen::Vector3d(width, 0, 0);
  p.v = Eigen::Vector3d(0, 0, height);
  p.param = trunk;
  p.seed = seed;
  return p;
}

// The renderer skips every a outside PanelOutline::coverableSpan(); that is only
// allowed if panelCovers() is false there, for every height of the band.
TEST(PanelCoverableSpan, NothingOutsideTheSpanIsSolid) {
  const TextureBank tex = TextureBank::generate(7);
  SynthRandom r(11, 3);
  long solid = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const PanelMaterial m = trial % 2 ? PanelMaterial::Tree : PanelMaterial::Conifer;
    const double w = r.uniform(0.8, 9.0), h = r.uniform(2.0, 20.0);
    const Panel p = tree(m, w, h, static_cast<float>(r.uniform(0.05, 0.5)), static_cast<std::uint32_t>(trial * 37));
    const double b0 = r.uniform(0.0, 1.0), b1 = std::min(1.0, b0 + r.uniform(0.0, 0.2));
    double aLo = -1, aHi = -1;
    const bool any = PanelOutline(p, tex, w, h).coverableSpan(b0, b1, aLo, aHi);
    for (int i = 0; i <= 40; ++i) {
      const double b = b0 + (b1 - b0) * i / 40.0;
      for (int j = 0; j <= 400; ++j) {
        const double a = j / 400.0;
        if (!panelCovers(p, tex, a, b, w, h)) continue;
        ++solid;
        ASSERT_TRUE(any) << trial << " b " << b << " a " << a;
        ASSERT_GE(a, aLo) << trial << " b " << b;
        ASSERT_LE(a, aHi) << trial << " b " << b;
      }
    }
  }
  EXPECT_GT(solid, 100000);  // the property was checked on many solid points
}

TEST(PanelCoverableSpan, BelowTheCrownOnlyTheTrunkAndAboveTheConeNothing) {
  const TextureBank tex = TextureBank::generate(7);
  // A 4 m wide, 10 m tall tree whose trunk is 30 % of its height: below
  // 0.8 · 3 m only the trunk, 0.06·4 + 0.1 = 0.16 m either side of the middle.
  const Panel p = tree(PanelMaterial::Tree, 4, 10, 0.3f, 1);
  double aLo, aHi;
  ASSERT_TRUE(PanelOutline(p, tex, 4, 10).coverableSpan(0.0, 0.2, aLo, aHi));
  EXPECT_NEAR(aLo, 0.5 - 0.16 / 4, 1e-6);
  EXPECT_NEAR(aHi, 0.5 + 0.16 / 4, 1e-6);
  // Through the crown's centre the ellipse allows ±√1.3 / 2 of the width: all of it.
  ASSERT_TRUE(PanelOutline(p, tex, 4, 10).coverableSpan(0.6, 0.7, aLo, aHi));
  EXPECT_EQ(aLo, 0.0);
  EXPECT_EQ(aHi, 1.0);
  // A conifer's cone is 1.25 × half its width at the band's bottom.
  const Panel c = tree(PanelMaterial::Conifer, 4, 10, 0.2f, 1);
  ASSERT_TRUE(PanelOutline(c, tex, 4, 10).coverableSpan(0.6, 0.7, aLo, aHi));
  EXPECT_NEAR(aHi - 0.5, 1.25 * 0.5 * (1 - 4.0 / 8.0), 1e-6);
  // Other materials are not bounded.
  Panel wall = tree(PanelMaterial::Facade, 4, 10, 3.0f, 1);
  ASSERT_TRUE(PanelOutline(wall, tex, 4, 10).coverableSpan(0.1, 0.2, aLo, aHi));
  EXPECT_EQ(aLo, 0.0);
  EXPECT_EQ(aHi, 1.0);
}

}  // namespace
}  // namespace digihead
