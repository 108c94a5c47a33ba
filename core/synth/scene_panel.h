#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "synth/texture_bank.h"

namespace digihead {

/// What a panel is made of: decides its outline (coverage) and its shading.
enum class PanelMaterial : std::uint8_t { Tree, Conifer, GrassWall, Facade, CarBody, CarFront, Pole, Post, GuardRail, Rock, Sign, Person };

/// A vertical rectangle in the world, the one primitive every roadside object
/// is built from (trees are two crossed panels, buildings and cars are boxes).
/// Its outline inside the rectangle is given by panelCovers(), which the
/// renderer and the ray caster of the ground truth share, so the truth sees
/// exactly what was drawn.
struct Panel {
  Eigen::Vector3d origin;  ///< bottom-left corner, world metres
  Eigen::Vector3d u;       ///< width edge (horizontal)
  Eigen::Vector3d v;       ///< height edge (vertical)
  PanelMaterial material = PanelMaterial::Pole;
  float colour[3] = {0.3f, 0.3f, 0.3f};  ///< albedo, BGR, linear
  std::uint32_t seed = 0;
  float param = 0;  ///< material-specific: trunk fraction, floor height, …
};

/// A panel's outline with everything that does not depend on the point
/// worked out once: the renderer tests hundreds of pixels of each panel.
/// covers() is the definition of what is solid; panelCovers() calls it.
class PanelOutline {
 public:
  PanelOutline(const Panel& p, const TextureBank& textures, double width, double height);
  /// Whether local point (a, b) ∈ [0,1]² (a along u, b along v) is solid.
  bool covers(double a, double b) const;
  /// A conservative bound on covers() over a band of heights: for every b in
  /// [bMin, bMax] ⊆ [0, 1], covers(a, b) is false for every a outside
  /// [aLo, aHi]. False when nothing in the band is solid. The renderer uses it
  /// to skip the empty parts of a tree's rectangle; it never changes what is drawn.
  bool coverableSpan(double bMin, double bMax, double& aLo, double& aHi) const;

 private:
  const Panel& m_p;
  const MipTexture& m_alpha;  // the material's alpha texture (foliage, grass) or stains
  double m_w, m_h, m_off;
  double m_trunkHalf, m_trunkTop, m_trunkSolidTop, m_crownBottom, m_cy, m_ry, m_rx;
  double m_alphaSureInside, m_alphaSureOutside;  // thresholds beyond which the alpha lookup cannot matter
  static constexpr double kCrownReach = 1.3;  // a crown's ellipse measure beyond which nothing is drawn
  static constexpr double kConeReach = 1.25;  // a cone's reach beyond its nominal half-width
};

/// Whether local point (a, b) ∈ [0,1]² of the panel (a along u, b along v)
/// is solid.
bool panelCovers(const Panel& p, const TextureBank& textures, double a, double b);
/// Same, with the panel's width |u| and height |v| (metres) already known.
bool panelCovers(const Panel& p, const TextureBank& textures, double a, double b, double width, double height);

inline PanelOutline::PanelOutline(const Panel& p, const TextureBank& t, double w, double h)
    : m_p(p),
      m_alpha(p.material == PanelMaterial::GrassWall ? t.tallGrassAlpha
              : p.material == PanelMaterial::Rock    ? t.stains
                                                     : t.foliageAlpha),
      m_w(w), m_h(h), m_off((p.seed & 1023) * 7.0) {
  const bool tree = p.material == PanelMaterial::Tree;
  m_trunkHalf = 0.015 * w + 0.1;
  m_trunkTop = p.param * h;
  m_trunkSolidTop = m_trunkTop + (tree ? 0.3 : 0.2) * (h - m_trunkTop);
  m_crownBottom = tree ? 0.8 * m_trunkTop : m_trunkTop;
  m_cy = 0.5 * (h + m_trunkTop);
  m_ry = 0.5 * (h - m_trunkTop) * 1.05;
  m_rx = 0.5 * w;
  const double lo = static_cast<double>(m_alpha.minValue()) - 1e-6, hi = static_cast<double>(m_alpha.maxValue()) + 1e-6;
  m_alphaSureInside = tree ? 0.35 + 0.95 * lo : 0.55 + 0.7 * lo;
  m_alphaSureOutside = tree ? 0.35 + 0.95 * hi : 0.55 + 0.7 * hi;
}

inline bool PanelOutline::covers(double a, double b) const {
  if (a < 0 || a > 1 || b < 0 || b > 1) return false;
  const double w = m_w, h = m_h;
  const double x = a * w, y = b * h;
  float s[1];
  switch (m_p.material) {
    case PanelMaterial::Tree: {
      if (std::abs(x - 0.5 * w) < m_trunkHalf && y < m_trunkSolidTop) return true;
      if (y < m_crownBottom) return false;
      const double e = ((x - 0.5 * w) / m_rx) * ((x - 0.5 * w) / m_rx) + ((y - m_cy) / m_ry) * ((y - m_cy) / m_ry);
      if (e > kCrownReach) return false;
      // Deep inside or far out the leaf density cannot change the answer: skip the lookup.
      if (e < m_alphaSureInside) return true;
      if (e >= m_alphaSureOutside) return false;
      m_alpha.sample(x / m_alpha.texel() + m_off, y / m_alpha.texel() + m_off, 0, s);
      return e < 0.35 + 0.95 * s[0];
    }
    case PanelMaterial::Conifer: {
      if (std::abs(x - 0.5 * w) < m_trunkHalf && y < m_trunkSolidTop) return true;
      if (y < m_trunkTop) return false;
      const double half = 0.5 * w * (1 - (y - m_trunkTop) / (h - m_trunkTop));
      const double dx = std::abs(x - 0.5 * w);
      if (dx > kConeReach * half) return false;
      if (dx < half * m_alphaSureInside) return true;
      if (dx >= half * m_alphaSureOutside) return false;
      m_alpha.sample(x / m_alpha.texel() + m_off, y / m_alpha.texel() + m_off, 0, s);
      return dx < half * (0.55 + 0.7 * s[0]);
    }
    case PanelMaterial::GrassWall: {
      if (b < 0.7) return true;
      m_alpha.sample(x / m_alpha.texel() + m_off, (h - y) / m_alpha.texel() + m_off, 0, s);
      return s[0] > 0.5;  // above 70 % of the height only the blades
    }
    case PanelMaterial::Rock: {
      m_alpha.sample(x / 0.05 + m_off, y / 0.05, 0, s);
      const double e = (a - 0.5) * (a - 0.5) / 0.25 + (b - 0.35) * (b - 0.35) / 0.42;
      return e < 0.75 + 0.4 * (s[0] - 1);
    }
    case PanelMaterial::Person: {
      // A head narrower than the shoulders, and a gap between the legs.
      const double ax = std::abs(a - 0.5);
      if (b > 0.87) return (ax / 0.2) * (ax / 0.2) + ((b - 0.935) / 0.065) * ((b - 0.935) / 0.065) < 1;
      if (b < 0.45) return ax > 0.05 && ax < 0.42;
      return true;
    }
    default:
      return true;
  }
}

}  // namespace digihead

namespace digihead {

/// Appends the four vertical faces of a box standing on the ground (a car, a
/// building): sides use `side`, the two ends `end`.
/// @param centre  ground point (world x, y) of the box centre
/// @param heading direction of its length (rad, CCW from +x)
void appendBoxPanels(std::vector<Panel>& out, const Eigen::Vector2d& centre, double heading, double length, double width,
                     double height, PanelMaterial side, PanelMaterial end, const float colour[3], std::uint32_t seed, float param);

}  // namespace digihead
