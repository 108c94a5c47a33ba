#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "synth/camera_pose.h"
#include "synth/route.h"
#include "synth/route_index.h"
#include "synth/scene_panel.h"
#include "synth/synth_options.h"
#include "synth/texture_bank.h"

namespace digihead {

class SynthRandom;

/// What the centre ray of a camera hits first (static scene only).
struct RayHit {
  enum Kind { Ground = 0, Object = 1, Sky = 2 } kind = Sky;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< world point (Ground/Object)
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit ray direction (all kinds)
  double distance = 0;  ///< metres from the camera (0 for Sky)
};

/// A road bump (manhole, crack, pothole) at route position s.
struct RoadBump {
  double s = 0;
  double strength = 0;  ///< peak body pitch response, radians
  double side = 0;      ///< −1 … 1: which wheel hits it (roll response)
};

/// The shadow an object casts on the ground (suburb): a convex outline in
/// world x, y. Trees let some light through; buildings and cars do not.
struct GroundShadow {
  std::vector<Eigen::Vector2d> outline;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;   ///< of a circle about centre holding the outline
  bool foliage = false;
};

/// The static synthetic world: the route and its road, the scenery along it
/// (panels), textures, sun and the far landscape. Built once from the route
/// seed (not the drive seed), so a reverse drive sees the same world.
/// Immutable after construction and safe to share between threads.
class SynthWorld {
 public:
  /// @param sLo, sHi the part of the route the drive can see (scenery is made there)
  SynthWorld(SynthStyle style, std::uint64_t routeSeed, Route route, double sLo, double sHi,
             SynthConditions conditions = SynthConditions::Day);

  SynthStyle style() const { return m_style; }
  SynthConditions conditions() const { return m_conditions; }
  std::uint64_t seed() const { return m_seed; }
  /// Ground shadows of trees, buildings and parked cars (suburb; empty otherwise).
  const std::vector<GroundShadow>& shadows() const { return m_shadows; }
  const Route& route() const { return m_route; }
  const RouteIndex& routeIndex() const { return m_index; }
  const RoadProfile& road() const { return m_road; }
  const CityGrid& grid() const { return m_grid; }
  const TextureBank& textures() const { return m_textures; }
  const std::vector<Panel>& panels() const { return m_panels; }
  const std::vector<RoadBump>& bumps() const { return m_bumps; }

  /// Unit vector towards the sun (world).
  const Eigen::Vector3d& sun() const { return m_sun; }
  /// Forest density 0…1 at route position s (mountain; 0 in the city).
  double forest(double s) const;
  /// Shade over the road at s: 0 open sky … 1 tunnel of trees.
  double shade(double s) const;
  /// Elevation (radians) of each far-landscape layer at world azimuth `azimuth`
  /// (all at once: the sky asks for every layer at each pixel).
  static constexpr int kFarLayers = 3;
  void farLayerElevations(double azimuth, double (&out)[kFarLayers]) const;

  /// Indices of panels whose centre lies within `radius` of (x, y).
  void panelsNear(double x, double y, double radius, std::vector<std::uint32_t>& out) const;

  /// First static surface along the ray from `origin` in direction `dir`:
  /// objects (panels) and the ground plane within kGroundRange; otherwise Sky
  /// (the point at infinity along the ray).
  RayHit castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
  static constexpr double kGroundRange = 2000;
  static constexpr double kViewDistance = 320;

  static RoadProfile roadFor(SynthStyle style);
  /// The street grid of a street-grid style (the suburb's blocks are shorter and it turns more often).
  static CityGrid gridFor(SynthStyle style);

 private:
  void buildMountain(std::uint64_t seed, double sLo, double sHi);
  void buildCity(std::uint64_t seed, double sLo, double sHi);
  void addPanel(const Panel& p);
  void addTree(std::uint64_t seed, const Eigen::Vector2d& at, const Eigen::Vector2d& along, double height, bool conifer);
  void addBox(const Eigen::Vector2d& centre, double heading, double length, double width, double height,
              PanelMaterial side, PanelMaterial end, const float colour[3], std::uint32_t seed, float param);
  bool nearRoad(double x, double y, double clearance) const;
  void addShadow(std::vector<Eigen::Vector2d> points, bool foliage);
  void addPerson(const Eigen::Vector2d& at, const Eigen::Vector2d& facing, SynthRandom& r);
  static long long cellKey(int cx, int cy) { return (static_cast<long long>(cx) << 32) ^ static_cast<unsigned>(cy); }

  SynthStyle m_style;
  SynthConditions m_conditions;
  std::uint64_t m_seed;
  std::vector<GroundShadow> m_shadows;
  Route m_route;
  RouteIndex m_index;
  RoadProfile m_road;
  CityGrid m_grid;
  TextureBank m_textures;
  std::vector<Panel> m_panels;
  std::unordered_map<long long, std::vector<std::uint32_t>> m_cells;
  static constexpr double kCell = 25;
  std::vector<RoadBump> m_bumps;
  std::vector<float> m_forest;  // per metre of s
  std::vector<float> m_far[kFarLayers];  // elevation per azimuth step
  Eigen::Vector3d m_sun;
};

}  // namespace digihead
