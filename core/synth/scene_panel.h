#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace digihead {

struct TextureBank;

/// What a panel is made of: decides its outline (coverage) and its shading.
enum class PanelMaterial : std::uint8_t { Tree, Conifer, GrassWall, Facade, CarBody, CarFront, Pole, Post, GuardRail, Rock, Sign };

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

/// Whether local point (a, b) ∈ [0,1]² of the panel (a along u, b along v)
/// is solid.
bool panelCovers(const Panel& p, const TextureBank& textures, double a, double b);
/// Same, with the panel's width |u| and height |v| (metres) already known.
bool panelCovers(const Panel& p, const TextureBank& textures, double a, double b, double width, double height);

/// A conservative bound on panelCovers() over a band of heights: for every
/// b in [bMin, bMax] ⊆ [0, 1], panelCovers(p, …, a, b, …) is false for every
/// a outside [aLo, aHi]. Returns false when no a is covered in the band. The
/// renderer uses it to skip the empty parts of a tree's rectangle without
/// testing each pixel; it never changes what is drawn.
bool panelCoverableSpan(const Panel& p, double bMin, double bMax, double width, double height, double& aLo, double& aHi);

}  // namespace digihead

namespace digihead {

/// Appends the four vertical faces of a box standing on the ground (a car, a
/// building): sides use `side`, the two ends `end`.
/// @param centre  ground point (world x, y) of the box centre
/// @param heading direction of its length (rad, CCW from +x)
void appendBoxPanels(std::vector<Panel>& out, const Eigen::Vector2d& centre, double heading, double length, double width,
                     double height, PanelMaterial side, PanelMaterial end, const float colour[3], std::uint32_t seed, float param);

}  // namespace digihead
