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

bool PanelOutline::coverableSpan(double bMin, double bMax, double& aLo, double& aHi) const {
  aLo = 0;
  aHi = 1;
  if (bMax < bMin) return false;
  const bool tree = m_p.material == PanelMaterial::Tree, conifer = m_p.material == PanelMaterial::Conifer;
  if ((!tree && !conifer) || m_w <= 0 || m_h <= 0) return true;
  if (!(m_h - m_trunkTop > 0)) return true;  // degenerate crown: no bound
  // Heights widened by far more than rounding, so the bound stays conservative.
  const double y0 = bMin * m_h - 1e-6 * m_h, y1 = bMax * m_h + 1e-6 * m_h;
  double half = -1;  // half-width of the coverable a-range around 0.5
  if (y0 < m_trunkSolidTop) half = m_trunkHalf / m_w;
  if (tree && y1 >= m_crownBottom) {
    // Crown ellipse: (2(a − ½))² + ((y − cy)/ry)² ≤ kCrownReach where anything is drawn.
    const double lo = std::max(y0, m_crownBottom);
    const double dy = (m_cy >= lo && m_cy <= y1) ? 0.0 : std::min(std::abs(lo - m_cy), std::abs(y1 - m_cy)) / m_ry;
    if (dy * dy <= kCrownReach) half = std::max(half, 0.5 * std::sqrt(kCrownReach - dy * dy));
  }
  if (conifer && y1 >= m_trunkTop) {
    // Cone: |x − w/2| ≤ kConeReach · half(y), widest at the lowest height of the band.
    const double lo = std::max(y0, m_trunkTop);
    const double coneHalf = 0.5 * m_w * (1 - (lo - m_trunkTop) / (m_h - m_trunkTop));
    if (coneHalf >= 0) half = std::max(half, kConeReach * coneHalf / m_w);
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
