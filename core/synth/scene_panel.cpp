#include "synth/scene_panel.h"

#include <algorithm>
#include <cmath>

#include "synth/texture_bank.h"

namespace digihead {

bool panelCovers(const Panel& p, const TextureBank& t, double a, double b) {
  return panelCovers(p, t, a, b, p.u.norm(), p.v.norm());
}

bool panelCovers(const Panel& p, const TextureBank& t, double a, double b, double w, double h) {
  if (a < 0 || a > 1 || b < 0 || b > 1) return false;
  const double x = a * w, y = b * h;
  const double off = (p.seed & 1023) * 7.0;
  float s[1];
  switch (p.material) {
    case PanelMaterial::Tree: {
      const double trunkTop = p.param * h;
      if (std::abs(x - 0.5 * w) < 0.015 * w + 0.1 && y < trunkTop + 0.3 * (h - trunkTop)) return true;
      if (y < 0.8 * trunkTop) return false;
      const double cy = 0.5 * (h + trunkTop), ry = 0.5 * (h - trunkTop) * 1.05, rx = 0.5 * w;
      const double e = ((x - 0.5 * w) / rx) * ((x - 0.5 * w) / rx) + ((y - cy) / ry) * ((y - cy) / ry);
      if (e > 1.3) return false;
      // Deep inside or far out the leaf density cannot change the answer: skip the lookup.
      if (e < 0.35 + 0.95 * (static_cast<double>(t.foliageAlpha.minValue()) - 1e-6)) return true;
      if (e >= 0.35 + 0.95 * (static_cast<double>(t.foliageAlpha.maxValue()) + 1e-6)) return false;
      t.foliageAlpha.sample(x / t.foliageAlpha.texel() + off, y / t.foliageAlpha.texel() + off, 0, s);
      return e < 0.35 + 0.95 * s[0];
    }
    case PanelMaterial::Conifer: {
      const double trunkTop = p.param * h;
      if (std::abs(x - 0.5 * w) < 0.015 * w + 0.1 && y < trunkTop + 0.2 * (h - trunkTop)) return true;
      if (y < trunkTop) return false;
      const double half = 0.5 * w * (1 - (y - trunkTop) / (h - trunkTop));
      const double dx = std::abs(x - 0.5 * w);
      if (dx > 1.25 * half) return false;
      if (dx < half * (0.55 + 0.7 * (static_cast<double>(t.foliageAlpha.minValue()) - 1e-6))) return true;
      if (dx >= half * (0.55 + 0.7 * (static_cast<double>(t.foliageAlpha.maxValue()) + 1e-6))) return false;
      t.foliageAlpha.sample(x / t.foliageAlpha.texel() + off, y / t.foliageAlpha.texel() + off, 0, s);
      return dx < half * (0.55 + 0.7 * s[0]);
    }
    case PanelMaterial::GrassWall: {
      if (b < 0.7) return true;
      t.tallGrassAlpha.sample(x / t.tallGrassAlpha.texel() + off, (h - y) / t.tallGrassAlpha.texel() + off, 0, s);
      return s[0] > 0.5;  // above 70 % of the height only the blades
    }
    case PanelMaterial::Rock: {
      t.stains.sample(x / 0.05 + off, y / 0.05, 0, s);
      const double e = (a - 0.5) * (a - 0.5) / 0.25 + (b - 0.35) * (b - 0.35) / 0.42;
      return e < 0.75 + 0.4 * (s[0] - 1);
    }
    default:
      return true;
  }
}

bool panelCoverableSpan(const Panel& p, double bMin, double bMax, double w, double h, double& aLo, double& aHi) {
  aLo = 0;
  aHi = 1;
  if (bMax < bMin) return false;
  const bool tree = p.material == PanelMaterial::Tree, conifer = p.material == PanelMaterial::Conifer;
  if ((!tree && !conifer) || w <= 0 || h <= 0) return true;
  const double trunkTop = p.param * h;
  if (!(h - trunkTop > 0)) return true;  // degenerate crown: no bound
  // Heights widened by far more than rounding, so the bound stays conservative.
  const double y0 = bMin * h - 1e-6 * h, y1 = bMax * h + 1e-6 * h;
  double half = -1;  // half-width of the coverable a-range around 0.5
  const double trunkHalf = (0.015 * w + 0.1) / w;
  if (y0 < trunkTop + (tree ? 0.3 : 0.2) * (h - trunkTop)) half = trunkHalf;
  if (tree && y1 >= 0.8 * trunkTop) {
    // Crown ellipse: ((x − w/2)/(w/2))² + ((y − cy)/ry)² ≤ 1.3 where anything is drawn.
    const double cy = 0.5 * (h + trunkTop), ry = 0.5 * (h - trunkTop) * 1.05;
    const double lo = std::max(y0, 0.8 * trunkTop);
    const double dy = (cy >= lo && cy <= y1) ? 0.0 : std::min(std::abs(lo - cy), std::abs(y1 - cy)) / ry;
    if (dy * dy <= 1.3) half = std::max(half, 0.5 * std::sqrt(1.3 - dy * dy));
  }
  if (conifer && y1 >= trunkTop) {
    // Cone: |x − w/2| ≤ 1.25 · half(y), widest at the lowest height of the band.
    const double lo = std::max(y0, trunkTop);
    const double coneHalf = 0.5 * w * (1 - (lo - trunkTop) / (h - trunkTop));
    if (coneHalf >= 0) half = std::max(half, 1.25 * coneHalf / w);
  }
  if (half < 0) return false;
  half = half * (1 + 1e-9) + 1e-9;
  aLo = std::max(0.0, 0.5 - half);
  aHi = std::min(1.0, 0.5 + half);
  return true;
}

}  // namespace digihead

namespace digihead {

void appendBoxPanels(std::vector<Panel>& out, const Eigen::Vector2d& c, double heading, double length, double width,
                     double height, PanelMaterial side, PanelMaterial end, const float colour[3], std::uint32_t seed, float param) {
  const Eigen::Vector2d f(std::cos(heading), std::sin(heading)), l(-f.y(), f.x());
  const Eigen::Vector2d corners[4] = {c - 0.5 * length * f - 0.5 * width * l, c + 0.5 * length * f - 0.5 * width * l,
                                      c + 0.5 * length * f + 0.5 * width * l, c - 0.5 * length * f + 0.5 * width * l};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = corners[k], b = corners[(k + 1) % 4];
    Panel p;
    p.material = (k % 2 == 0) ? side : end;
    std::copy(colour, colour + 3, p.colour);
    p.seed = seed + static_cast<std::uint32_t>(k);
    p.param = param;
    p.origin = Eigen::Vector3d(a.x(), a.y(), 0);
    p.u = Eigen::Vector3d(b.x() - a.x(), b.y() - a.y(), 0);
    p.v = Eigen::Vector3d(0, 0, height);
    out.push_back(p);
  }
}

}  // namespace digihead
