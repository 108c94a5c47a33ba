#include "synth/scene_panel.h"

#include <algorithm>
#include <cmath>

#include "synth/texture_bank.h"

namespace digihead {

bool panelCovers(const Panel& p, const TextureBank& t, double a, double b) {
  return panelCovers(p, t, a, b, p.u.norm(), p.v.norm());
}

bool panelCovers(const Panel& p, const TextureBank& t, double a, double b, double w, double h) {
  return PanelOutline(p, t, w, h).covers(a, b);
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
